// While a job of this page solves on this machine, playback pauses: the software renderer takes
// 60-90 % of a core, which the solver needs. Pressing play during the solve plays anyway (and
// is not undone until that stretch of solving ends). The new motion plays when it arrives
// (session.js); a solve that ends without one (failed, cancelled, refused) resumes what it paused.
// "This machine": the page came from a loopback address, so the server (and, with its embedded
// worker, the solver) runs where the browser does; the View tab's switch decides otherwise.

const ACTIVE = new Set(['submitting', 'queued', 'running']);
const NO_MOTION = new Set(['failed', 'cancelled', 'rejected']);

export function sameMachine(hostname) {
  const h = String(hostname ?? '').replace(/^\[|\]$/g, '').toLowerCase();
  return h === 'localhost' || h.endsWith('.localhost') || h === '::1' || /^127\./.test(h);
}

// timeline: {play(), pause(), playing}; enabled(): whether to pause at all.
export function createSolvePause({ bus, timeline, enabled }) {
  let solving = false;
  let pausedByUs = false;
  bus.on('job', (job) => {
    const active = ACTIVE.has(job?.status);
    if (active && !solving) {
      solving = true;
      if (enabled() && timeline.playing) { pausedByUs = true; timeline.pause(); }
    } else if (!active && solving) {
      solving = false;
      if (pausedByUs && NO_MOTION.has(job?.status) && !timeline.playing) timeline.play();
      pausedByUs = false;
    }
  });
  // Played during the solve: the person wants it; nothing to resume afterwards.
  bus.on('playing', (p) => { if (p && solving) pausedByUs = false; });
  return { get solving() { return solving; } };
}
