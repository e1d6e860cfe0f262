// Reads the first member of a CDR (XCDR1) sample without decoding the rest.
// Every per-robot type starts with `@key string robot_id`, so the console can
// skip the frames of robots it does not show (100 robots' laser scans at 10 Hz)
// for the cost of a few byte reads.

const decoder = new TextDecoder();

/**
 * The leading string member of a CDR-encapsulated sample, or null if the bytes
 * are too short or the length is implausible. Handles both byte orders
 * (encapsulation 0x0000 big endian, 0x0001 little endian).
 * @param {Uint8Array} bytes
 * @returns {string|null}
 */
export function peekKeyString(bytes) {
  if (!bytes || bytes.length < 8) return null;
  const littleEndian = (bytes[1] & 0x01) === 1;
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const length = view.getUint32(4, littleEndian);  // includes the terminating NUL
  if (length === 0 || 8 + length > bytes.length) return null;
  return decoder.decode(bytes.subarray(8, 8 + length - 1));
}
