/** `count` and `noun`, in the plural unless the count is one: "1 frame", "19 frames". */
export const plural = (count: number, noun: string): string => `${count} ${noun}${count === 1 ? '' : 's'}`;
