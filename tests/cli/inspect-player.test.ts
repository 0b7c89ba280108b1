/**
 * `md3-toon inspect` of a player: its parts' diagnostics and, per skin, what is missing: on a
 * player made broken on purpose, and on the players pack (major's `leth` skin names effect
 * images that live in another pack, and has no icon).
 */
import { existsSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { zipSync } from 'fflate';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { PlayerSummary } from '../../src/cli/inspect-player.js';
import { writeMD3 } from '../../src/formats/md3/write.js';
import { run } from '../utils/cli.js';
import { makeModel } from '../utils/md3-fixtures.js';
import { OPENARENA_PK3 } from '../utils/openarena.js';

const P = 'models/players/wreck/';
let dir: string;
let pk3: string;

/** A part with the tags named (frames 2, two box surfaces: body and trim). */
function part(tags: string[]): Uint8Array {
  const model = makeModel(2);
  model.tags = {
    names: tags,
    origins: new Float32Array(2 * tags.length * 3),
    axes: new Float32Array(2 * tags.length * 9).map((_, i) => ((i % 9) % 4 === 0 ? 1 : 0)),
  };
  model.surfaces[0].name = 'body';
  model.surfaces[1].name = 'trim';
  return writeMD3(model);
}

beforeAll(() => {
  dir = mkdtempSync(join(tmpdir(), 'md3-toon-inspect-player-'));
  pk3 = join(dir, 'wreck.pk3');
  const text = (s: string) => new TextEncoder().encode(s);
  writeFileSync(
    pk3,
    zipSync({
      [`${P}lower.md3`]: part(['tag_torso']),
      // No tag_weapon: the weapon would sit at the torso's origin.
      [`${P}upper.md3`]: part(['tag_head']),
      [`${P}head.md3`]: part([]),
      [`${P}lower_default.skin`]: text(`body,${P}skin.tga\ntrim,${P}skin.tga\n`),
      // trim has no entry; body names an image that is not there.
      [`${P}upper_default.skin`]: text(`body,${P}gone.tga\n`),
      [`${P}head_default.skin`]: text(`body,${P}skin.tga\ntrim,${P}skin.tga\n`),
      [`${P}icon_default.tga`]: new Uint8Array(18),
      [`${P}skin.tga`]: new Uint8Array(18),
      // A variant with one part only.
      [`${P}lower_red.skin`]: text(`body,${P}skin.tga\n`),
    }),
  );
});
afterAll(() => rmSync(dir, { recursive: true, force: true }));

describe('inspect of a player', () => {
  it("lists its parts' diagnostics and, per skin, what is missing", async () => {
    const r = await run('inspect', '--json', `${pk3}:${P}`);
    expect(r.stderr).toBe('');
    expect(r.code).toBe(0);
    const summary = JSON.parse(r.stdout) as PlayerSummary;
    const codes = summary.diagnostics.map((d) => `${d.code} ${d.where}`);
    expect(codes).toContain(`MISSING_TAG ${P}upper.md3`);
    expect(codes).toContain(`NO_ANIMATION_CFG ${P}`);
    expect(codes).toContain(`INCOMPLETE_SKIN ${P}`);
    expect(summary.diagnostics.find((d) => d.code === 'MISSING_TAG')?.message).toMatch(
      /no tag_weapon/,
    );
    const missing = summary.missing.map((m) => `${m.skin} ${m.part} ${m.code} ${m.where}`);
    expect(missing).toEqual(
      expect.arrayContaining([
        `default upper MISSING_IMAGE ${P}upper.md3: body`,
        `default upper NO_SHADER ${P}upper.md3: trim`,
        `red upper MISSING_SKIN ${P}`,
        `red head MISSING_SKIN ${P}`,
        `red head MISSING_ICON ${P}`,
      ]),
    );
    // What is there is not said missing: lower and head of the default skin are whole.
    expect(
      missing.filter((m) => m.startsWith('default lower') || m.startsWith('default head')),
    ).toEqual([]);
    expect(summary.missing.find((m) => m.code === 'MISSING_IMAGE')?.message).toContain(
      `${P}gone.tga`,
    );
  });

  it('says the same in its readable form', async () => {
    const r = await run('inspect', `${pk3}:${P}`);
    expect(r.code).toBe(0);
    expect(r.stdout).toMatch(/ {2}diagnostics: 3\n/);
    expect(r.stdout).toMatch(/ {4}MISSING_TAG: models\/players\/wreck\/upper\.md3: no tag_weapon/);
    expect(r.stdout).toMatch(/ {4}skin default, upper: MISSING_IMAGE: .*gone\.tga/);
  });

  it.runIf(existsSync(OPENARENA_PK3))(
    "finds what the players pack's own skins lack, and nothing for a whole player",
    async () => {
      const major = JSON.parse(
        (await run('inspect', '--json', `${OPENARENA_PK3}:models/players/major`)).stdout,
      ) as PlayerSummary;
      expect(major.diagnostics).toEqual([]);
      expect(major.missing.map((m) => `${m.skin} ${m.part} ${m.code}`).sort()).toEqual([
        'leth head MISSING_ICON',
        'leth lower MISSING_IMAGE',
        'leth upper MISSING_IMAGE',
      ]);
      expect(major.missing[0].message).toContain('textures/effects/tinfx2.tga');
      const sergei = JSON.parse(
        (await run('inspect', '--json', `${OPENARENA_PK3}:models/players/sergei`)).stdout,
      ) as PlayerSummary;
      expect(sergei.missing.filter((m) => m.skin === 'default')).toEqual([]);
    },
  );
});
