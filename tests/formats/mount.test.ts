import { describe, expect, it } from 'vitest';
import { folderMount } from '../../src/formats/mount.js';

describe('folderMount', () => {
  it.each([
    ['/srv/q3/baseq3/models/players/sarge', 'models/players/sarge/'],
    ['/srv/q3/baseq3/Models/players/Sarge/', 'Models/players/Sarge/'],
    ['/__input/models/players/sergei/', 'models/players/sergei/'],
    ['C:\\Downloads\\sarge', 'models/players/sarge/'],
    ['/home/me/sarge', 'models/players/sarge/'],
    // A folder named "models" itself holds no player folder name.
    ['/home/me/models', 'models/players/models/'],
  ])('mounts %s at %s', (folder, mount) => {
    expect(folderMount(folder)).toBe(mount);
  });
});
