// `npm run bench` (core): speed, then the full accuracy table (`npm run bench:accuracy` alone runs the latter).
export {};
await import('./speed.ts');
await import('./accuracy.ts');
