export {};
// `npm run bench`: speed first, then accuracy (pass --quick for a shorter accuracy run).
await import('./speed.ts');
await import('./accuracy.ts');
