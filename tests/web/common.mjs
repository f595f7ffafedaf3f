// Helpers shared by the web tests' scripts: a small JSON-schema checker (the subset insd's
// channel schemas use), CSV reading of a recording, number comparison.
import fs from "node:fs";
import path from "node:path";

// Checks value against a JSON schema's type/properties/items/enum/minItems; returns the first
// mismatch as a string, or null. Properties not in the schema are errors too (a schema that
// does not describe its messages is a bug).
export function schemaMismatch(schema, value, where = "$") {
  const types = schema.type === undefined ? [] : Array.isArray(schema.type) ? schema.type : [schema.type];
  const typeOf = (v) => (v === null ? "null" : Array.isArray(v) ? "array" : Number.isInteger(v) ? "integer" : typeof v);
  if (types.length) {
    const t = typeOf(value);
    const ok = types.some((want) => want === t || (want === "number" && t === "integer"));
    if (!ok) return `${where}: ${t} where the schema says ${types.join("|")}`;
  }
  if (schema.enum && !schema.enum.includes(value)) return `${where}: ${value} not in ${schema.enum}`;
  if (typeOf(value) === "object" && schema.properties) {
    for (const k of Object.keys(value)) {
      if (!(k in schema.properties)) return `${where}.${k}: not in the schema`;
      const m = schemaMismatch(schema.properties[k], value[k], `${where}.${k}`);
      if (m) return m;
    }
    for (const k of Object.keys(schema.properties)) if (!(k in value)) return `${where}.${k}: missing`;
  }
  if (Array.isArray(value)) {
    if (schema.minItems !== undefined && value.length < schema.minItems) return `${where}: fewer than ${schema.minItems} items`;
    if (schema.items) for (let i = 0; i < value.length; ++i) {
      const m = schemaMismatch(schema.items, value[i], `${where}[${i}]`);
      if (m) return m;
    }
  }
  return null;
}

// Rows of an ASL CSV (first line the header), keyed by their first column (the timestamp, as text).
export function readCsv(file) {
  const lines = fs.readFileSync(file, "utf8").split("\n").filter((l) => l.length);
  const header = lines[0].replace(/^#/, "").split(",").map((h) => h.replace(/ \[.*\]$/, ""));
  const rows = new Map();
  for (const line of lines.slice(1)) {
    const cells = line.split(",");
    const row = {};
    header.forEach((h, i) => { row[h] = cells[i]; });
    rows.set(cells[0], row);
  }
  return rows;
}

export function num(cell) { return cell === undefined || cell === "" ? null : Number(cell); }

// Equal as the same double up to a conversion's rounding (degrees from radians).
export function close(a, b, tol = 1e-9) {
  if (a === null || b === null) return a === b;
  return Math.abs(a - b) <= tol * Math.max(1, Math.abs(a), Math.abs(b));
}

export function fail(message) {
  console.error(`FAIL: ${message}`);
  process.exit(1);
}

export function readJson(file) { return JSON.parse(fs.readFileSync(file, "utf8")); }
export function writeJson(file, value) { fs.mkdirSync(path.dirname(file), { recursive: true }); fs.writeFileSync(file, JSON.stringify(value)); }
export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
