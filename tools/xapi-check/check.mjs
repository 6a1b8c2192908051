// Validates an xAPI export (a JSON array of statements) with Learning Locker's
// xapi-validation, the conformance-tested validator of an LRS. Prints the problems of each
// invalid statement and exits 1; prints "ok N statements" and exits 0 when all are valid.
// Usage: node check.mjs FILE.json
import { readFileSync } from 'node:fs';
import validation from 'xapi-validation';

const validate = validation.default ?? validation;
const file = process.argv[2];
const statements = JSON.parse(readFileSync(file, 'utf8'));
if (!Array.isArray(statements) || statements.length === 0) {
  console.log(`${file}: expected a non-empty JSON array of statements`);
  process.exit(1);
}
let bad = 0;
statements.forEach((s, i) => {
  const warnings = validate(s);
  if (warnings.length > 0) {
    bad++;
    console.log(`statement ${i} (${s.verb && s.verb.id}):`);
    for (const w of warnings) console.log(`  ${(w.path || []).join('.')}: ${w.message || w.constructor.name}`);
  }
});
if (bad > 0) process.exit(1);
console.log(`ok ${statements.length} statements`);
