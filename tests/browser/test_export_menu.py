"""The Export menu downloads the files the server writes from the job (GET /api/jobs/{id}/result?format=...):
a .glb that starts with glTF's magic and is the server's file byte for byte, a .gltf that three.js's
loader plays to the motion's last pose, a CSV, and a format the motion cannot be written in said in words;
in real Chromium against a live server."""

import json
import re
import struct
import urllib.request

from playwright.sync_api import Page, expect
from studio_page import gltf_animation, side_tab, solve_in_page, unexpected

SPEC = {"kind": "particle", "mass": 1.0, "start": 0.0, "end": 1.2, "duration": 1.0, "steps": 40}


def open_export_menu(page: Page):
    """The GUI's Export folder (View tab), opened if it is closed (its title says so in aria-expanded)."""
    side_tab(page, "View")
    title = page.locator(".lil-gui > .lil-title", has_text=re.compile(r"^Export$"))
    if title.get_attribute("aria-expanded") == "false":
        title.click()
    expect(title).to_have_attribute("aria-expanded", "true")
    return title.locator("xpath=..")


def test_the_export_menu_downloads_the_servers_files(page: Page, physanim_server, console_errors):
    job, motion = solve_in_page(page, SPEC, "true")
    menu = open_export_menu(page)
    for label in ("glTF binary (.glb)", "glTF (.gltf)", "BVH (.bvh)", "CSV (.csv)", "Motion (.json)",
                  "screenshot (.png)"):
        expect(menu.get_by_role("button", name=label)).to_be_visible()

    with page.expect_download() as d:
        menu.get_by_role("button", name="glTF binary (.glb)").click()
    assert d.value.suggested_filename == f"physanim-particle-{job['id'][:8]}.glb"
    glb = open(d.value.path(), "rb").read()
    assert glb[:4] == b"glTF" and struct.unpack_from("<II", glb, 4) == (2, len(glb))
    with urllib.request.urlopen(f"{physanim_server.url}/api/jobs/{job['id']}/result?format=glb", timeout=30) as r:
        assert glb == r.read()

    with page.expect_download() as d:
        menu.get_by_role("button", name="glTF (.gltf)").click()
    text = open(d.value.path()).read()
    times, values = gltf_animation(json.loads(text))[("particle", "translation")]
    assert len(times) == len(motion["times"])
    assert max(abs(v - w) for v, w in zip(values[-1], motion["bodies"]["particle"]["position"][-1],
                                          strict=True)) < 1e-6
    # three.js's own loader, in the page, plays it to the motion's last position
    last = page.evaluate("""async (text) => {
        const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
        const { AnimationMixer, LoopOnce, Vector3 } = await import('three');
        const gltf = await new GLTFLoader().parseAsync(text, '');
        const mixer = new AnimationMixer(gltf.scene);
        const action = mixer.clipAction(gltf.animations[0]).setLoop(LoopOnce, 1);
        action.clampWhenFinished = true;
        action.play();
        mixer.setTime(gltf.animations[0].duration);
        gltf.scene.updateMatrixWorld(true);
        return gltf.scene.getObjectByName('particle').getWorldPosition(new Vector3()).toArray();
    }""", text)
    assert max(abs(v - w) for v, w in zip(last, motion["bodies"]["particle"]["position"][-1], strict=True)) < 1e-6
    assert abs(last[0] - SPEC["end"]) < 1e-6

    with page.expect_download() as d:
        menu.get_by_role("button", name="CSV (.csv)").click()
    assert open(d.value.path()).readline().startswith("t [s]")

    # A particle has no skeleton: the server's refusal is said where the page says errors.
    menu.get_by_role("button", name="BVH (.bvh)").click()
    expect(page.locator(".job-error")).to_contain_text("BVH (.bvh) export:")
    assert unexpected(console_errors, allowed=("422",)) == []
