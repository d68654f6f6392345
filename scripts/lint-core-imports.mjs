// Keeps packages/core pure: no DOM, rendering or Node built-ins may be imported there.
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';

const banned = [/^three(\/|$)/, /^react(\/|$)/, /^node:/, /^(fs|path|os|child_process|url|stream)$/];
const problems = [];
function walk(dir) {
  for (const name of readdirSync(dir)) {
    const p = join(dir, name);
    if (statSync(p).isDirectory()) walk(p);
    else if (p.endsWith('.ts') && !p.endsWith('.test.ts')) {
      const src = readFileSync(p, 'utf8');
      for (const m of src.matchAll(/from\s+['"]([^'"]+)['"]/g)) {
        if (banned.some((re) => re.test(m[1]))) problems.push(`${p}: imports "${m[1]}"`);
      }
    }
  }
}
walk('packages/core/src');
if (problems.length) {
  console.error('packages/core must stay pure (no DOM, rendering or Node imports):\n' + problems.join('\n'));
  process.exit(1);
}
console.log('lint: packages/core imports are clean');
