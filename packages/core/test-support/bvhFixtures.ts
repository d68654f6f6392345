/**
 * A three-joint BVH whose middle joint `b` has OFFSET 0 and position channels (as Blender gives a
 * twist bone on its parent's head): on its parent `a` in frame 0, `x` along X in frame 1.
 */
export const jointOnParentBvh = (x: number): string => `HIERARCHY
ROOT a { OFFSET 0 0 0 CHANNELS 3 Zrotation Xrotation Yrotation
  JOINT b { OFFSET 0 0 0 CHANNELS 4 Xposition Yposition Zposition Zrotation
    JOINT c { OFFSET 0 2 0 CHANNELS 3 Zrotation Xrotation Yrotation
      End Site { OFFSET 0 1 0 } } } }
MOTION
Frames: 2
Frame Time: 0.1
0 0 0 0 0 0 10 0 0 0
0 0 0 ${x} 0 0 20 0 0 0
`;
