// Keep and share the set-up: base64 JSON in the URL hash (a shared link reproduces it) and in localStorage.

const STORAGE_KEY = "cranksim.setup.v1"; // localStorage key of the last set-up.
const HASH_KEY = "setup"; // "#setup=<base64url JSON>"

function toBase64Url(text) {
  const bytes = new TextEncoder().encode(text);
  let bin = "";
  for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(bin).replaceAll("+", "-").replaceAll("/", "_").replace(/=+$/, "");
}

function fromBase64Url(text) {
  const bin = atob(text.replaceAll("-", "+").replaceAll("_", "/"));
  return new TextDecoder().decode(Uint8Array.from(bin, (c) => c.charCodeAt(0)));
}

/** `{spec, options}` encoded for the URL hash. */
export function encodeSetup(setup) {
  return `#${HASH_KEY}=${toBase64Url(JSON.stringify(setup))}`;
}

/** The set-up in a URL hash, or null. */
export function decodeSetup(hash) {
  const m = String(hash ?? "").match(new RegExp(`${HASH_KEY}=([A-Za-z0-9_-]+)`));
  if (!m) return null;
  try {
    const setup = JSON.parse(fromBase64Url(m[1]));
    return setup && typeof setup.spec === "object" ? setup : null;
  } catch {
    return null;
  }
}

export function saveSetup(setup) {
  const hash = encodeSetup(setup);
  history.replaceState(null, "", hash);
  try {
    localStorage.setItem(STORAGE_KEY, JSON.stringify(setup));
  } catch {
    // Storage full or disabled: the URL still holds the set-up.
  }
  return hash;
}

export function loadStoredSetup() {
  try {
    const setup = JSON.parse(localStorage.getItem(STORAGE_KEY) ?? "null");
    return setup && typeof setup.spec === "object" ? setup : null;
  } catch {
    return null;
  }
}
