/** ParseShader and ParseStage: one definition read from compressed text. */
import { asciiLower } from '../q3.js';
import {
  ALPHA_FUNCS,
  ALPHA_GENS,
  atof,
  BLEND_SHORTHANDS,
  DST_FACTORS,
  GEN_FUNCS,
  pick,
  RGB_GENS,
  SORTS,
  SRC_FACTORS,
  TC_MODS,
  TCMOD_BUFFER,
} from './keywords.js';
import type { Cursor, Source } from './tokens.js';
import type {
  AlphaFunc,
  BlendFactor,
  CullMode,
  ShaderDiagnosticCode,
  ShaderStage,
} from './types.js';
import {
  MAX_IMAGE_ANIMATIONS,
  MAX_SHADER_DEFORMS,
  MAX_SHADER_STAGES,
  TR_MAX_TEXMODS,
} from './types.js';

interface StageDraft {
  map?: string;
  clampMap?: boolean;
  animMap?: { frequency: number; maps: string[] };
  videoMap?: string;
  blendFunc?: readonly [BlendFactor, BlendFactor];
  alphaFunc?: AlphaFunc;
  depthWrite: boolean;
  rgbGen?: string;
  alphaGen?: string;
  tcGen?: string;
  tcMod: string[];
}

export interface ShaderDraft {
  name: string;
  file: string;
  line: number;
  cull: CullMode;
  sort?: string;
  surfaceParms: string[];
  nopicmip: boolean;
  stages: ShaderStage[];
  deforms: string[];
  failure?: string;
}

/** A shader's definition fails: the engine draws its default shader. */
class Reject {
  readonly code: ShaderDiagnosticCode;
  readonly message: string;
  constructor(code: ShaderDiagnosticCode, message: string) {
    this.code = code;
    this.message = message;
  }
}

/** ParseShader, ParseStage and their helpers, over compressed text. */
export class DefinitionReader {
  readonly #cur: Cursor;
  readonly #source: Source;
  readonly #origin: (pos: number) => number;
  readonly #shader: ShaderDraft;
  #sky = false;

  constructor(cur: Cursor, source: Source, origin: (pos: number) => number, shader: ShaderDraft) {
    this.#cur = cur;
    this.#source = source;
    this.#origin = origin;
    this.#shader = shader;
  }

  /** Reads the definition; records a failure on the shader instead of throwing. */
  read(): void {
    try {
      this.#readShader();
    } catch (e) {
      if (!(e instanceof Reject)) throw e;
      this.#shader.failure = e.message;
      this.#report(e.code, `${e.message} (the engine draws its default shader)`);
    }
  }

  #report(code: ShaderDiagnosticCode, message: string): void {
    this.#source.report(code, this.#origin(this.#cur.tokenStart), message);
  }

  #warn(code: ShaderDiagnosticCode, message: string): void {
    this.#report(code, `shader '${this.#shader.name}': ${message}`);
  }

  #fail(code: ShaderDiagnosticCode, message: string): never {
    throw new Reject(code, `shader '${this.#shader.name}': ${message}`);
  }

  #token(allowLineBreaks: boolean): string {
    if (this.#cur.exhausted) this.#fail('TOO_MANY_SHADERS', 'too costly to read (tangled input)');
    return this.#cur.next(allowLineBreaks);
  }

  #arg(): string {
    return this.#token(false);
  }

  #readShader(): void {
    const shader = this.#shader;
    if (this.#token(true)[0] !== '{') this.#fail('MISSING_OPEN_BRACE', "expecting '{'");
    for (;;) {
      const token = this.#token(true);
      if (token === '') this.#fail('MISSING_CLOSE_BRACE', "no concluding '}'");
      if (token[0] === '}') break;
      if (token[0] === '{') {
        if (shader.stages.length >= MAX_SHADER_STAGES) {
          this.#fail('TOO_MANY_STAGES', `more than ${MAX_SHADER_STAGES} stages`);
        }
        shader.stages.push(this.#readStage());
        continue;
      }
      this.#globalKeyword(asciiLower(token), token);
    }
    if (shader.stages.length === 0 && !this.#sky && !shader.surfaceParms.includes('fog')) {
      this.#fail('NO_STAGES', 'no stages, and neither sky nor fog');
    }
  }

  #globalKeyword(key: string, token: string): void {
    const shader = this.#shader;
    if (key.startsWith('qer') || key === 'tesssize') {
      this.#cur.skipRestOfLine();
    } else if (key === 'q3map_sun' || key === 'q3map_sunext') {
      for (let i = 0; i < 6; i++) this.#arg();
      this.#cur.skipRestOfLine();
    } else if (key === 'deformvertexes') {
      this.#deform();
    } else if (key === 'clamptime' || key === 'light') {
      this.#arg();
    } else if (key.startsWith('q3map')) {
      this.#cur.skipRestOfLine();
    } else if (key === 'surfaceparm') {
      const parm = this.#arg();
      if (parm !== '') shader.surfaceParms.push(asciiLower(parm));
    } else if (key === 'nomipmaps' || key === 'nopicmip') {
      shader.nopicmip = true;
    } else if (key === 'polygonoffset' || key === 'entitymergable') {
      // Drawing details a toon renderer does without.
    } else if (key === 'fogparms') {
      if (!this.#vector(3)) this.#fail('BAD_VALUE', 'fogParms: expected ( r g b )');
      if (this.#arg() === '') this.#warn('MISSING_VALUE', "missing parm for 'fogParms'");
      else this.#cur.skipRestOfLine();
    } else if (key === 'portal') {
      shader.sort = 'portal';
    } else if (key === 'skyparms') {
      this.#sky = this.#arg() !== '' && this.#arg() !== '' && this.#arg() !== '';
      if (!this.#sky) this.#warn('MISSING_VALUE', "'skyParms' missing parameter");
    } else if (key === 'cull') {
      const value = this.#arg();
      const lower = asciiLower(value);
      if (value === '') this.#warn('MISSING_VALUE', 'missing cull parms');
      else if (lower === 'none' || lower === 'twosided' || lower === 'disable')
        shader.cull = 'none';
      else if (lower === 'back' || lower === 'backside' || lower === 'backsided')
        shader.cull = 'back';
      else this.#warn('BAD_VALUE', `invalid cull parm '${value}'`);
    } else if (key === 'sort') {
      const value = this.#arg();
      if (value === '') this.#warn('MISSING_VALUE', 'missing sort parameter');
      else shader.sort = pick(SORTS, value) ?? String(atof(value));
    } else {
      this.#fail('UNKNOWN_KEYWORD', `unknown general shader parameter '${token}'`);
    }
  }

  /** ParseDeform: records the subtype and the values the engine reads for it. */
  #deform(): void {
    const kind = this.#arg();
    if (kind === '') {
      this.#warn('MISSING_VALUE', 'missing deform parm');
      return;
    }
    if (this.#shader.deforms.length === MAX_SHADER_DEFORMS) {
      this.#warn('TOO_MANY_VALUES', `more than ${MAX_SHADER_DEFORMS} deformVertexes`);
      return;
    }
    const words = [kind];
    this.#shader.deforms.push(kind);
    const key = asciiLower(kind);
    const values = (n: number): boolean => {
      for (let i = 0; i < n; i++) {
        const v = this.#arg();
        if (v === '') {
          this.#warn('MISSING_VALUE', `missing deformVertexes ${kind} parm`);
          return false;
        }
        words.push(v);
      }
      return true;
    };
    if (key === 'bulge') values(3);
    else if (key === 'normal') values(2);
    else if (key === 'wave' || key === 'move') {
      if (values(key === 'wave' ? 1 : 3)) words.push(...this.#waveForm());
    } else if (
      key !== 'projectionshadow' &&
      key !== 'autosprite' &&
      key !== 'autosprite2' &&
      !key.startsWith('text')
    ) {
      this.#warn('BAD_VALUE', `unknown deformVertexes subtype '${kind}'`);
    }
    this.#shader.deforms[this.#shader.deforms.length - 1] = words.join(' ');
  }

  /** ParseWaveForm: function, base, amplitude, phase, frequency; stops at the first missing. */
  #waveForm(): string[] {
    const words: string[] = [];
    for (let i = 0; i < 5; i++) {
      const v = this.#arg();
      if (v === '') {
        this.#warn('MISSING_VALUE', 'missing waveform parm');
        break;
      }
      if (i === 0 && pick(GEN_FUNCS, v) === undefined) {
        this.#warn('BAD_VALUE', `invalid genfunc name '${v}' (the engine uses sin)`);
      }
      words.push(v);
    }
    return words;
  }

  /** ParseVector: "( a b c )" on one line, spaces required around the parentheses. */
  #vector(count: number): boolean {
    if (this.#arg() !== '(') return false;
    for (let i = 0; i < count; i++) if (this.#arg() === '') return false;
    return this.#arg() === ')';
  }

  #readStage(): ShaderStage {
    const stage: StageDraft = { depthWrite: true, tcMod: [] };
    let src: BlendFactor | undefined;
    let dst: BlendFactor | undefined;
    let depthExplicit = false;
    for (;;) {
      const token = this.#token(true);
      if (token === '') this.#fail('MISSING_CLOSE_BRACE', "no matching '}' for a stage");
      if (token[0] === '}') break;
      const key = asciiLower(token);
      if (key === 'map' || key === 'clampmap') {
        const path = this.#arg();
        if (path === '') this.#fail('MISSING_VALUE', `missing parameter for '${token}'`);
        const special = asciiLower(path);
        const builtin = key === 'map' && (special === '$whiteimage' || special === '$lightmap');
        stage.map = builtin ? special : path;
        stage.clampMap = key === 'clampmap' ? true : undefined;
      } else if (key === 'animmap') {
        this.#animMap(stage);
      } else if (key === 'videomap') {
        const name = this.#arg();
        if (name === '') this.#fail('MISSING_VALUE', "missing parameter for 'videoMap'");
        stage.videoMap = name;
      } else if (key === 'alphafunc') {
        const value = this.#arg();
        if (value === '') this.#fail('MISSING_VALUE', "missing parameter for 'alphaFunc'");
        stage.alphaFunc = pick(ALPHA_FUNCS, value);
        if (stage.alphaFunc === undefined) this.#warn('BAD_VALUE', `invalid alphaFunc '${value}'`);
      } else if (key === 'depthfunc') {
        const value = asciiLower(this.#arg());
        if (value === '') this.#fail('MISSING_VALUE', "missing parameter for 'depthfunc'");
        if (value !== 'lequal' && value !== 'equal') {
          this.#warn('BAD_VALUE', `unknown depthfunc '${value}'`);
        }
      } else if (key === 'detail') {
        // A detail stage stays unless r_detailTextures is 0 (its default is 1).
      } else if (key === 'blendfunc') {
        const first = this.#arg();
        if (first === '') {
          this.#warn('MISSING_VALUE', 'missing parm for blendFunc');
          continue;
        }
        const shorthand = BLEND_SHORTHANDS.get(asciiLower(first));
        if (shorthand !== undefined) {
          [src, dst] = shorthand;
        } else {
          src = this.#factor(SRC_FACTORS, first);
          const second = this.#arg();
          if (second === '') {
            this.#warn('MISSING_VALUE', 'missing parm for blendFunc');
            continue;
          }
          dst = this.#factor(DST_FACTORS, second);
        }
        if (!depthExplicit) stage.depthWrite = false;
      } else if (key === 'rgbgen' || key === 'alphagen') {
        this.#colorGen(stage, key === 'rgbgen');
      } else if (key === 'texgen' || key === 'tcgen') {
        this.#tcGen(stage);
      } else if (key === 'tcmod') {
        this.#tcMod(stage);
      } else if (key === 'depthwrite') {
        stage.depthWrite = true;
        depthExplicit = true;
      } else {
        this.#fail('UNKNOWN_KEYWORD', `unknown stage parameter '${token}'`);
      }
    }
    if (src === 'GL_ONE' && dst === 'GL_ZERO') {
      src = dst = undefined;
      stage.depthWrite = true;
    }
    if (src !== undefined && dst === undefined) {
      // GL_State raises ERR_DROP ("invalid dst blend state bits") when it draws this stage.
      this.#fail('MISSING_VALUE', 'blendFunc without a destination factor');
    }
    if (src !== undefined && dst !== undefined) stage.blendFunc = [src, dst];
    return stage;
  }

  #factor(table: ReadonlyMap<string, BlendFactor>, name: string): BlendFactor {
    const factor = pick(table, name);
    if (factor !== undefined) return factor;
    this.#warn('BAD_VALUE', `unknown blend mode '${name}', substituting GL_ONE`);
    return 'GL_ONE';
  }

  #animMap(stage: StageDraft): void {
    const frequency = this.#arg();
    if (frequency === '') this.#fail('MISSING_VALUE', "missing parameter for 'animMap'");
    const maps: string[] = [];
    let total = 0;
    for (let path = this.#arg(); path !== ''; path = this.#arg()) {
      if (maps.length < MAX_IMAGE_ANIMATIONS) maps.push(path);
      total++;
    }
    if (total > MAX_IMAGE_ANIMATIONS) {
      this.#warn('TOO_MANY_VALUES', `animMap has ${total} images; the engine keeps 8`);
    }
    stage.animMap = { frequency: atof(frequency), maps };
    if (maps.length > 0) {
      stage.map = maps[0];
      stage.clampMap = undefined;
    }
  }

  #colorGen(stage: StageDraft, rgb: boolean): void {
    const keyword = rgb ? 'rgbGen' : 'alphaGen';
    const value = this.#arg();
    if (value === '') {
      this.#warn('MISSING_VALUE', `missing parameters for ${keyword}`);
      return;
    }
    const lower = asciiLower(value);
    let gen: string | undefined;
    if (lower === 'wave') {
      this.#waveForm();
      gen = 'wave';
    } else if (lower === 'const') {
      if (rgb) this.#vector(3);
      else this.#arg();
      gen = 'const';
    } else if (!rgb && lower === 'portal') {
      this.#arg();
      gen = 'portal';
    } else {
      gen = pick(rgb ? RGB_GENS : ALPHA_GENS, value);
    }
    if (gen === undefined) this.#warn('BAD_VALUE', `unknown ${keyword} parameter '${value}'`);
    else if (rgb) stage.rgbGen = gen;
    else stage.alphaGen = gen;
  }

  #tcGen(stage: StageDraft): void {
    const value = this.#arg();
    const lower = asciiLower(value);
    if (value === '') this.#warn('MISSING_VALUE', 'missing texgen parm');
    else if (lower === 'environment' || lower === 'lightmap') stage.tcGen = lower;
    else if (lower === 'texture' || lower === 'base') stage.tcGen = 'texture';
    else if (lower === 'vector') {
      this.#vector(3);
      this.#vector(3);
      stage.tcGen = 'vector';
    } else this.#warn('BAD_VALUE', `unknown texgen parm '${value}'`);
  }

  #tcMod(stage: StageDraft): void {
    const words: string[] = [];
    for (let w = this.#arg(); w !== ''; w = this.#arg()) words.push(w);
    if (stage.tcMod.length === TR_MAX_TEXMODS) {
      this.#fail('TOO_MANY_VALUES', `more than ${TR_MAX_TEXMODS} tcMods in a stage (ERR_DROP)`);
    }
    const line = `${words.join(' ')} `.slice(0, TCMOD_BUFFER).trimEnd();
    stage.tcMod.push(line);
    const kind = line.split(' ')[0];
    const wants = TC_MODS[asciiLower(kind)];
    if (wants === undefined) this.#warn('BAD_VALUE', `unknown tcMod '${kind}'`);
    else if (line.split(' ').length - 1 < wants)
      this.#warn('MISSING_VALUE', `missing ${kind} parms`);
  }
}
