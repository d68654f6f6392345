import * as THREE from 'three';

/**
 * Soft shadow maps on a renderer: the shot's and every 3D viewport's, so both show the same
 * shadows. Costs nothing while no light casts one (the costume layer's shadow switch).
 */
export function useShadows(gl: THREE.WebGLRenderer): void {
  gl.shadowMap.enabled = true;
  // Filtered (PCF) edges; three.js has folded its "soft" variant into this one.
  gl.shadowMap.type = THREE.PCFShadowMap;
}

/** The shot's floor colour (light grey), and a darker one that suits the editor's dark views. */
export const SHOT_FLOOR = 0xc9cfd6;
export const EDITOR_FLOOR = 0x5b6472;

/** The ground at y = 0 that takes the shadows: a matte plane 40 m square in `colour`. */
export function shadowFloor(colour: number): THREE.Mesh {
  const floor = new THREE.Mesh(new THREE.PlaneGeometry(40, 40), new THREE.MeshStandardMaterial({ color: colour, roughness: 1 }));
  floor.rotation.x = -Math.PI / 2;
  floor.receiveShadow = true;
  floor.name = 'shadow floor';
  return floor;
}
