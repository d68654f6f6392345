export * from './math/vec3.ts';
export * from './camera/camera.ts';
export * from './skeleton/skeleton.ts';
export * from './skeleton/pose.ts';
export * from './solve/problem.ts';
export * from './document/index.ts';
