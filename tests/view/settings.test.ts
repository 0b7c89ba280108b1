import { describe, expect, it } from 'vitest';
import {
  parseHexColor,
  parseSettings,
  SETTING_DEFAULTS,
  SETTING_KEYS,
  SETTINGS,
  type SettingKey,
  serializeSettings,
} from '../../src/view/settings.js';

const APP_DEFAULTS = SETTING_DEFAULTS;

function parse(query: string) {
  const warnings: string[] = [];
  const params = parseSettings(query, { warn: (m) => warnings.push(m) });
  return { params, warnings };
}

/** The setting a URL name (or an older alias) stands for. */
function keyOf(name: string): SettingKey {
  const key = SETTING_KEYS.find(
    (k) => SETTINGS[k].name === name || SETTINGS[k].urlAliases.includes(name),
  );
  if (!key) throw new Error(`no setting ${name}`);
  return key;
}

describe('parseSettings', () => {
  it('gives the defaults for an empty query, without warnings', () => {
    for (const q of ['', '?']) {
      const { params, warnings } = parse(q);
      expect(params).toEqual(APP_DEFAULTS);
      expect(warnings).toEqual([]);
    }
  });

  it('does not share the default light array', () => {
    const { params } = parse('');
    params.light[0] = 99;
    expect(APP_DEFAULTS.light[0]).toBe(0.4);
  });

  it('reads every parameter', () => {
    const { params, warnings } = parse(
      '?tones=3&thresholds=0.2,0.6&shading=0.3&light=1,-2,0.5&lightSpace=view' +
        '&outline=silhouette&width=6&outlineColor=%23ff8000&crease=45&normals=computed' +
        '&color=texture&frame=2.5&field-of-view=30&yaw=-45&pitch=30&margin=0.05&background=fff',
    );
    expect(warnings).toEqual([]);
    expect(params).toEqual({
      tones: 3,
      thresholds: [0.2, 0.6],
      shadingFactor: 0.3,
      light: [1, -2, 0.5],
      lightSpace: 'view',
      outline: 'silhouette',
      outlineWidth: 6,
      outlineColor: 0xff8000,
      crease: 45,
      outlineEdges: 'auto',
      outlineDepthRatio: 1,
      outlineLengthTaper: 0,
      outlineColorFrom: 'color',
      outlineRampFactor: 0.5,
      outlineStyle: 'ink',
      outlineSeed: 1,
      normals: 'computed',
      color: 'texture',
      frame: 2.5,
      fieldOfView: 30,
      yaw: -45,
      pitch: 30,
      margin: 0.05,
      background: 0xffffff,
      model: undefined,
      render: false,
      mode: 'cel',
      shade: 'vertex',
      buckets: 4,
      sketchMethod: 'cpu',
      mapping: 'screen',
      strokeScale: 1,
      blend: 0,
      debug: 'none',
      strokes: undefined,
      player: undefined,
      skin: 'default',
      legsAnimation: undefined,
      torsoAnimation: undefined,
      time: undefined,
      lod: 0,
      maxDownload: 256,
      maxInflated: 256,
      maxTexturePixels: 32,
      maxShaderText: 8,
      maxFile: 32,
      largeModels: false,
      antialias: true,
    });
  });

  it('reads the sketch and player parameters', () => {
    const { params, warnings } = parse(
      '?mode=sketch&buckets=5&thresholds=-0.5,0,0.4,0.8&sketch=gpu&mapping=object&strokeScale=2' +
        '&blend=0.1&debug=buckets&antialias=0&model=/pak2.pk3&player=Sergei&skin=blue' +
        '&legs=LEGS_RUN&torso=TORSO_ATTACK&time=1500&lod=auto',
    );
    expect(warnings).toEqual([]);
    expect(params).toMatchObject({
      mode: 'sketch',
      buckets: 5,
      // Sketch thresholds are values of dot(N, L): negative ones are allowed.
      thresholds: [-0.5, 0, 0.4, 0.8],
      sketchMethod: 'gpu',
      mapping: 'object',
      strokeScale: 2,
      blend: 0.1,
      debug: 'buckets',
      antialias: false,
      model: '/pak2.pk3',
      player: 'sergei',
      skin: 'blue',
      legsAnimation: 'LEGS_RUN',
      torsoAnimation: 'TORSO_ATTACK',
      time: 1500,
      lod: 'auto',
    });
  });

  it.each([
    ['mode=sketch&buckets=3&thresholds=0.5', 'thresholds'],
    ['thresholds=-0.5', 'thresholds'],
    ['buckets=9', 'buckets'],
    ['sketch=both', 'sketch'],
    ['mapping=sphere', 'mapping'],
    ['strokeScale=0', 'strokeScale'],
    ['blend=2', 'blend'],
    ['legs=run', 'legs'],
    ['lod=3', 'lod'],
    ['player=../x', 'player'],
    ['model=//evil.example/x.pk3', 'model'],
  ])('ignores %s with a warning', (query, name) => {
    const { warnings } = parse(query);
    expect(warnings.join('\n')).toMatch(new RegExp(`${name}=`));
  });

  it('takes a transparent background and a weapon by short name or path', () => {
    expect(parse('background=transparent').params.background).toBe('transparent');
    expect(parse('background=Transparent').params.background).toBe('transparent');
    expect(parse('weapon=machinegun').params.weapon).toBe(
      'models/weapons2/machinegun/machinegun.md3',
    );
    expect(parse('weapon=Models\\Weapons2\\Rail\\railgun.md3').params.weapon).toBe(
      'models/weapons2/rail/railgun.md3',
    );
    expect(serializeSettings(parse('background=transparent&weapon=rail').params)).toBe(
      'background=transparent&weapon=models%2Fweapons2%2Frail%2Frail.md3',
    );
  });

  it('accepts URLSearchParams, and takes the last of repeated values', () => {
    expect(parseSettings(new URLSearchParams('tones=4&tones=5'), { warn: () => {} }).tones).toBe(5);
  });

  it.each([
    ['tones=1', 'tones'],
    ['tones=9', 'tones'],
    ['tones=2.5', 'tones'],
    ['tones=', 'tones'],
    ['tones=0x3', 'tones'],
    ['thresholds=0.5,0.7', 'thresholds'],
    ['tones=3&thresholds=0.7,0.2', 'thresholds'],
    ['tones=3&thresholds=0.2,0.2', 'thresholds'],
    ['tones=3&thresholds=0.2,1.5', 'thresholds'],
    ['tones=3&thresholds=0.2,', 'thresholds'],
    ['shading=-0.1', 'shading'],
    ['shading=2', 'shading'],
    ['light=1,2', 'light'],
    ['light=0,0,0', 'light'],
    ['light=1,2,x', 'light'],
    ['light=1,2,3,4', 'light'],
    ['lightSpace=camera', 'lightSpace'],
    ['outline=dashed', 'outline'],
    ['width=0', 'width'],
    ['width=-3', 'width'],
    ['width=65', 'width'],
    ['width=Infinity', 'width'],
    ['width=abc', 'width'],
    ['outlineColor=red', 'outlineColor'],
    ['outlineColor=12345', 'outlineColor'],
    ['crease=181', 'crease'],
    ['crease=-1', 'crease'],
    ['normals=smooth', 'normals'],
    ['color=rainbow', 'color'],
    ['frame=-1', 'frame'],
    ['frame=NaN', 'frame'],
    ['background=%23gg0000', 'background'],
    ['background=none', 'background'],
    ['weapon=../x.md3', 'weapon'],
    ['weapon=models/../x.md3', 'weapon'],
    ['weapon=/models/x.md3', 'weapon'],
    ['weapon=models/x.tga', 'weapon'],
    ['weapon=a b', 'weapon'],
  ])('ignores %s with a warning', (query, name) => {
    const { params, warnings } = parse(query);
    expect(warnings).toHaveLength(1);
    expect(warnings[0]).toContain(`${name}=`);
    const key = keyOf(name);
    expect(params[key]).toEqual(APP_DEFAULTS[key]);
  });

  it('warns about unknown parameters and keeps the valid ones', () => {
    const { params, warnings } = parse('bogus=1&tones=4&width=nope');
    expect(params.tones).toBe(4);
    expect(params.outlineWidth).toBe(APP_DEFAULTS.outlineWidth);
    expect(warnings).toHaveLength(2);
    expect(warnings[0]).toContain('"bogus"');
  });

  it('checks thresholds against the given tones', () => {
    expect(parse('tones=4&thresholds=0.1,0.5,0.9').params.thresholds).toEqual([0.1, 0.5, 0.9]);
    // Invalid tones fall back to 2: then one threshold is expected.
    expect(parse('tones=12&thresholds=0.3').params).toMatchObject({ tones: 2, thresholds: [0.3] });
  });

  it('accepts frame 0 and whole frames', () => {
    expect(parse('frame=0').params.frame).toBe(0);
    expect(parse('frame=3').params.frame).toBe(3);
    expect(parse('frame=1e0').params.frame).toBe(1);
  });
});

describe('parseHexColor', () => {
  it.each([
    ['000000', 0],
    ['#20242c', 0x20242c],
    ['0xFF8000', 0xff8000],
    ['f80', 0xff8800],
    ['#ABC', 0xaabbcc],
  ])('%s', (text, value) => {
    expect(parseHexColor(text)).toBe(value);
  });

  it.each(['', '#', 'ff', 'ffff', 'fffffff', 'xyz', '#12345g'])('rejects %j', (text) => {
    expect(parseHexColor(text)).toBeUndefined();
  });
});

describe('serializeSettings', () => {
  it('writes only what differs from the defaults, and parses back to the same settings', () => {
    expect(serializeSettings(parse('').params)).toBe('');
    const query =
      'mode=sketch&buckets=5&thresholds=-0.5,0,0.4,0.8&sketch=gpu&mapping=object&strokeScale=2' +
      '&blend=0.1&light=1,-2,0.5&outlineColor=ff8000&background=ffffff&antialias=0&lod=auto' +
      '&model=/pak2.pk3&player=sergei&skin=blue&legs=LEGS_RUN&time=1500&frame=2.5';
    const { params } = parse(query);
    const text = serializeSettings(params);
    const again = parse(text);
    expect(again.warnings).toEqual([]);
    expect(again.params).toEqual(params);
    expect(text).not.toMatch(/tones=|render=/);
  });

  it('writes each setting under its name, and reads the older names of old links', () => {
    const old = parse('width=6&shading=0.3&sketch=gpu&strokeScale=2&lightSpace=view&legs=LEGS_RUN');
    expect(old.warnings).toEqual([]);
    expect(serializeSettings(old.params)).toBe(
      'shading-factor=0.3&sketch-method=gpu&stroke-scale=2&light-space=view&outline-width=6' +
        '&legs-animation=LEGS_RUN',
    );
    // The name wins over an older alias given beside it.
    expect(parse('outline-width=2&width=6').params.outlineWidth).toBe(2);
  });
});

describe('outline-edges', () => {
  it('reads auto or a list of edge classes, in the table order, each once', () => {
    expect(parse('?outline-edges=auto').params.outlineEdges).toBe('auto');
    expect(parse('?outline-edges=boundary,backface').params.outlineEdges).toEqual([
      'backface',
      'boundary',
    ]);
    expect(parse('?outline-edges=crease').params.outlineEdges).toEqual(['crease']);
    expect(SETTINGS.outlineEdges.format(['silhouette', 'boundary'])).toBe('silhouette,boundary');
  });

  it('warns of an unknown class or one named twice, and keeps auto', () => {
    for (const bad of ['edges', 'crease,crease', 'backface,,crease', '']) {
      const { params, warnings } = parse(`?outline-edges=${bad}`);
      expect(params.outlineEdges, bad).toBe('auto');
      expect(warnings.join(' '), bad).toMatch(/outline-edges/);
    }
  });
});
