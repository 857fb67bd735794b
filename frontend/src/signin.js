// Signing in: the API key the page sends (Authorization: Bearer <key>), kept in localStorage so a
// reload stays signed in. A server that requires keys answers 401; api.js then asks here, and this
// shows one small dialog (shared by every request that was refused meanwhile) with the server's
// sentence. Signing out forgets the key. No key at all is what an open server expects.

const STORAGE = 'physanim.apiKey';
let pending = null; // the dialog on screen, as a promise of "a key was given"
let memory = null; // the key when localStorage is unavailable

function stored() {
  try { return globalThis.localStorage?.getItem(STORAGE) || null; } catch { return null; }
}

export function authorization() {
  const key = currentKey();
  return key ? { Authorization: `Bearer ${key}` } : {};
}

export function signOut() {
  memory = null;
  try { globalThis.localStorage?.removeItem(STORAGE); } catch { /* private mode: nothing kept */ }
}

// Resolves true once the person has given a key (stored), false if they cancel.
export function signIn(why = '') {
  if (typeof document === 'undefined') return Promise.resolve(false);
  if (!pending) pending = dialog(why).finally(() => { pending = null; });
  return pending;
}

function dialog(why) {
  return new Promise((resolve) => {
    const box = document.createElement('dialog');
    box.className = 'signin';
    box.innerHTML = `<form method="dialog">
      <h2>Sign in</h2>
      <p class="signin-why"></p>
      <label>API key <input name="key" type="password" autocomplete="current-password" required></label>
      <menu><button value="cancel" type="button" class="signin-cancel">Cancel</button>
            <button value="ok" class="signin-ok">Sign in</button></menu></form>`;
    box.querySelector('.signin-why').textContent = stored() ? `The key was refused: ${why}` : why;
    const input = box.querySelector('input');
    const close = (given) => {
      box.close();
      box.remove();
      resolve(given);
    };
    box.querySelector('form').addEventListener('submit', (e) => {
      e.preventDefault();
      const key = input.value.trim();
      if (!key) return;
      try { globalThis.localStorage?.setItem(STORAGE, key); } catch { /* kept for this page only */ }
      memory = key;
      close(true);
    });
    box.querySelector('.signin-cancel').addEventListener('click', () => close(false));
    box.addEventListener('cancel', (e) => { e.preventDefault(); close(false); });
    document.body.append(box);
    box.showModal();
    input.focus();
  });
}

function currentKey() {
  return stored() ?? memory;
}
