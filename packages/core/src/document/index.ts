export * from './schema.ts';
export * from './migrations.ts';
export * from './loadDocument.ts';
export * from './serializeDocument.ts';
export * from './newDocument.ts';
export * from './edits.ts';
export * from './timeline.ts';
