import { describe, expect, it } from 'vitest';
import { followPerson } from './followPerson.ts';
import type { RawKeypoint } from './keypointJson.ts';

/** A person as 18 keypoints: a 100 × 300 px figure whose top left corner is at (x, y). */
const person = (x: number, y: number, size = 1, confidence = 0.9): RawKeypoint[] =>
  Array.from({ length: 18 }, (_, i): RawKeypoint => [x + size * 100 * (i % 2), y + size * 300 * (i / 17), confidence]);
const frame = (...people: RawKeypoint[][]) => ({ source: '', people });

describe('followPerson (one person through a pose estimator\'s frames)', () => {
  it('starts with the largest person and follows them, whatever order the estimator lists people in', () => {
    // The subject (large, walking right) and a bystander (small, still), listed in changing order.
    const frames = Array.from({ length: 8 }, (_, t) => (t % 3 ? frame(person(500, 100, 0.5), person(100 + 10 * t, 100)) : frame(person(100 + 10 * t, 100), person(500, 100, 0.5))));
    const { keypoints, crowded } = followPerson(frames, 0.3);
    expect(crowded).toBe(8);
    keypoints.forEach((k, t) => expect(k![0][0]).toBe(100 + 10 * t));
  });

  it('tells two people of a size apart by where they are going as they cross', () => {
    // The subject walks right, the other left, 10 px a frame each, one size: in frame 11 the other
    // is nearer where the subject was (5 px) than the subject is (10 px). Listed in either order.
    const frames = Array.from({ length: 20 }, (_, t) => {
      const a = person(100 + 10 * t, 100), b = person(305 - 10 * t, 100);
      return t % 2 ? frame(b, a) : frame(a, b);
    });
    // The first frame's largest: the same size, so the first listed.
    const { keypoints, doubtful } = followPerson(frames, 0.3);
    keypoints.forEach((k, t) => expect(k![0][0]).toBe(100 + 10 * t));
    // Right as they pass each other both are within a quarter of a size of where the subject
    // should be: those frames are reported, the rest are not.
    // (205 - 20t px apart, a quarter of a size 79 px: frames 7 to 14.)
    expect(doubtful).toEqual([7, 8, 9, 10, 11, 12, 13, 14]);
  });

  it('takes nobody while the subject is out of view and someone else is, and the largest again after ten frames without them', () => {
    const subject = (t: number) => person(100 + 5 * t, 100);
    const other = person(900, 100, 0.8);
    const frames = [frame(subject(0), other), frame(subject(1), other), ...Array.from({ length: 12 }, () => frame(other)), frame(subject(14), other)];
    const { keypoints, retaken } = followPerson(frames, 0.3);
    expect(keypoints[1]![0][0]).toBe(105);
    expect(retaken).toEqual([12]);
    // Missed in ten frames (2–11), the other person is taken from the twelfth on, and then followed.
    expect(keypoints.slice(2, 12).every((k) => k === null)).toBe(true);
    expect(keypoints[12]).toBe(other);
    expect(keypoints[14]).toBe(other);
  });

  it('says where the person it takes may be someone else: found again after a few frames unseen, or half a size from where they should be', () => {
    // The subject walks right and leaves the picture for six frames; a bystander of a size stands
    // where the subject would be by then, and is taken (keypoints cannot tell them apart), but now
    // the frame is reported. A frame or two unseen, as estimators drop people, is not.
    const subject = (t: number) => person(100 + 10 * t, 100);
    const bystander = person(100 + 10 * 10, 100);
    const frames = [...Array.from({ length: 4 }, (_, t) => frame(subject(t))), ...Array.from({ length: 6 }, () => frame()), frame(bystander), frame(bystander)];
    const { keypoints, doubtful, retaken } = followPerson(frames, 0.3);
    expect(keypoints[10]).toBe(bystander);
    expect([doubtful, retaken]).toEqual([[10], []]);
    const blink = [frame(subject(0)), frame(subject(1)), frame(), frame(), frame(subject(4))];
    expect(followPerson(blink, 0.3).doubtful).toEqual([]);
    // The subject gone in frame 4 with nobody missed: the one taken stands half a size (157 of
    // 316 px) from where the subject should be.
    const swapped = [...Array.from({ length: 4 }, (_, t) => frame(subject(t), person(170 + 127, 100))), frame(person(170 + 127, 100))];
    expect(followPerson(swapped, 0.3).doubtful).toEqual([4]);
  });

  it('reads only keypoints confident enough, and takes nobody from a frame of people with none', () => {
    const faint = person(0, 0, 3, 0.1);
    const { keypoints } = followPerson([frame(faint, person(400, 100)), frame(person(0, 0, 3, 0.1))], 0.3);
    expect(keypoints[0]![0][0]).toBe(400);
    expect(keypoints[1]).toBeNull();
  });
});
