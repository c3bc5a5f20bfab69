// JSON that keeps what structured clone keeps: typed arrays (as their kind and values), the
// non-finite numbers (NaN, ±Infinity; JSON would write null) and -0 (JSON writes 0). Doubles
// round-trip exactly (JSON numbers are written in the shortest form that reads back the same double).
const typedKinds = { Float64Array, Float32Array, Int32Array, Uint32Array, Int16Array, Uint16Array, Int8Array, Uint8Array };

export function toTypedJson(value) {
  return JSON.stringify(value, (_, v) => {
    if (typeof v === 'number' && (!Number.isFinite(v) || Object.is(v, -0))) return { $number: Object.is(v, -0) ? '-0' : String(v) };
    if (ArrayBuffer.isView(v) && !(v instanceof DataView)) return { $typed: v.constructor.name, values: Array.from(v) };
    return v;
  });
}

export function fromTypedJson(text) {
  return JSON.parse(text, (_, v) => {
    if (v && typeof v === 'object' && !Array.isArray(v)) {
      if (typeof v.$number === 'string' && Object.keys(v).length === 1) return Number(v.$number);
      if (typeof v.$typed === 'string' && typedKinds[v.$typed] && Array.isArray(v.values)) return typedKinds[v.$typed].from(v.values);
    }
    return v;
  });
}
