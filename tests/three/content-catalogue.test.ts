import { describe, expect, it } from 'vitest';
import { defaultPick } from '../../src/formats/catalogue.js';
import { VirtualFS } from '../../src/formats/vfs.js';
import { ContentCache } from '../../src/three/content.js';

const bytes = new Uint8Array([0]);
const player = (name: string) =>
  ['lower', 'upper', 'head'].map((p) => ({ path: `models/players/${name}/${p}.md3`, bytes }));

describe('ContentCache.catalogue', () => {
  it('is made once for what is mounted, and again after the VFS mounts more', async () => {
    const vfs = new VirtualFS();
    await vfs.addFiles([{ path: 'models/mapobjects/lamp.md3', bytes }]);
    const content = new ContentCache(vfs);
    const first = content.catalogue();
    expect(content.catalogue()).toBe(first);
    expect(defaultPick(first)).toEqual({ model: 'models/mapobjects/lamp.md3' });
    await vfs.addFiles(player('zed'));
    const second = content.catalogue();
    expect(second).not.toBe(first);
    expect(content.catalogue()).toBe(second);
    // A player comes first, whatever models there are.
    expect(defaultPick(second)).toEqual({ player: 'zed' });
  });

  it('picks nothing in content without an MD3', async () => {
    const vfs = new VirtualFS();
    await vfs.addFiles([{ path: 'scripts/a.shader', bytes }]);
    expect(defaultPick(new ContentCache(vfs).catalogue())).toBeUndefined();
  });
});
