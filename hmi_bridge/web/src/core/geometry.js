// Small pieces of geometry the panels share: joystick deflections, camera blob
// boxes, action-vector arrows. Units: metres and radians (IDL conventions).

/** Clamps (forward, left) into the unit disc, keeping its direction. */
export function clampDisc(forward, left) {
  const n = Math.hypot(forward, left);
  if (!(n > 1)) return [forward, left];
  return [forward / n, left / n];
}

/**
 * Joystick pad (thesis 4.7.1): a pointer at (px, py) on a square pad of side
 * `size` px, centre = no motion; up = forward, left of centre = turn left.
 * Returns [forward, left] within the unit disc. A small dead zone (fraction of
 * the half side) snaps to zero so a click on the crosshair means stop.
 */
export function padDeflection(px, py, size, deadZone = 0.06) {
  const half = size / 2;
  let forward = (half - py) / half;
  let left = (half - px) / half;
  [forward, left] = clampDisc(forward, left);
  if (Math.hypot(forward, left) < deadZone) return [0, 0];
  return [forward, left];
}

/** Pad pixel of a deflection (the inverse of padDeflection without the dead zone). */
export function padPoint(forward, left, size) {
  const half = size / 2;
  return [half - left * half, half - forward * half];
}

/**
 * Keyboard joystick: the set of held direction keys ("up", "down", "left",
 * "right") to [forward, left] in the unit disc; `fine` halves the deflection.
 */
export function keysDeflection(held, fine = false) {
  let forward = (held.has("up") ? 1 : 0) - (held.has("down") ? 1 : 0);
  let left = (held.has("left") ? 1 : 0) - (held.has("right") ? 1 : 0);
  [forward, left] = clampDisc(forward, left);
  const k = fine ? 0.5 : 1;
  return [forward * k, left * k];
}

/**
 * Where a camera blob (Blob_) sits in a vision panel of `width` x `height` px
 * showing a horizontal field of view `fov` (rad) with square pixels: bearing 0
 * at the centre, + (left) towards the left edge; size from the angular size.
 * Returns {x, y, w, h} of the box (top-left corner, px) or null if the blob
 * lies entirely outside the view or is malformed.
 */
export function blobBox(blob, fov, width, height) {
  const { bearing, angular_width: aw, angular_height: ah } = blob;
  if (![bearing, aw, ah, fov].every(Number.isFinite) || fov <= 0 || aw < 0 || ah < 0) return null;
  const pxPerRad = width / fov;
  const cx = width / 2 - bearing * pxPerRad;
  const w = Math.max(2, aw * pxPerRad);
  const h = Math.max(2, ah * pxPerRad);
  const x = cx - w / 2;
  if (x > width || x + w < 0) return null;
  return { x, y: height / 2 - h / 2, w, h };
}

/**
 * End point (world) of an action vector (magnitude, orientation relative to
 * the robot's heading theta) drawn from (x, y) with `metresPerUnit` metres per
 * unit of magnitude.
 */
export function arrowEnd(x, y, theta, vector, metresPerUnit) {
  const a = theta + vector.orientation;
  const l = vector.magnitude * metresPerUnit;
  return [x + l * Math.cos(a), y + l * Math.sin(a)];
}

/** Distance from point p to segment ab (all [x, y]). */
export function distanceToSegment(p, a, b) {
  const dx = b[0] - a[0];
  const dy = b[1] - a[1];
  const l2 = dx * dx + dy * dy;
  const t = l2 > 0 ? Math.max(0, Math.min(1, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2)) : 0;
  return Math.hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dy));
}
