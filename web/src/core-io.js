// Batches through the WASM core without copying the estimates out: the rows go straight into the
// module's memory and the estimates are read where the core wrote them. Browser and Node alike.

/** Rows per call: the core makes room for at most 65 536 (MAX_INPUT_ROWS). */
const CHUNK_ROWS = 1 << 16;

/**
 * Runs `rows` (a Float64Array of `inputStride` numbers per row; at most 65 536 rows) through
 * `core`; returns a view of the estimates (`outputStride` numbers per row) in `memory` (the
 * module's WebAssembly.Memory), valid until the next call on this core: copy what must be kept.
 */
export function pushRows(core, memory, rows, inputStride = 7, outputStride = 9) {
  const n = Math.floor(rows.length / inputStride);
  if (n > CHUNK_ROWS) throw new RangeError(`pushRows: ${n} rows in one call (at most ${CHUNK_ROWS})`);
  const input = core.inputBuffer(n);
  if (input === 0 && n > 0) throw new RangeError(`pushRows: the core made no room for ${n} rows`);
  new Float64Array(memory.buffer, input, n * inputStride).set(rows.subarray(0, n * inputStride));
  const out = core.pushInput(); // the memory may have grown: make the views only now
  return new Float64Array(memory.buffer, out, n * outputStride);
}
