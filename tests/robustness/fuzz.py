#!/usr/bin/python3
"""Deterministic fuzz suite for malformed input to `pulvis check` and `pulvis run` (issue 15).

  fuzz.py PULVIS SRC_DIR [--list] [--only CLASS[,CLASS...]] [--jobs N] [--keep DIR]

Generates several hundred malformed scenes, overrides and data files from the text of real scenes
(tests/scenes/settle_box.yaml, tests/scenes/coupled_settle.yaml,
cases/heated_plate_spreading/scene_short.yaml, cases/blade_spreading/scene.yaml) with a fixed seed,
runs `pulvis check` on each (and, when the check accepts it, a short `pulvis run`), and holds the
program to its contract: bad input exits 2 with a message naming the file and the line, before
anything runs; never a signal, a hang, exit 1, or an invalid scene accepted. A small control group
of valid variants must pass check and run. Exit status 0 only if every case is ok.
See tests/robustness/README.md.
"""

import argparse
import concurrent.futures
import os
import random
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import yamltext as Y  # noqa: E402

SEED = 12345
CHECK_TIMEOUT = 10
RUN_TIMEOUT = 30

BASES = {
    # name: scene path (relative to SRC_DIR), data files beside it the scene references, whether
    # it has a substrate, the end time of the short run
    'settle': ('tests/scenes/settle_box.yaml', [], False, '2e-4'),
    'coupled': ('tests/scenes/coupled_settle.yaml', [], True, '4e-4'),
    'heated': ('cases/heated_plate_spreading/scene_short.yaml', ['pa12_psd.csv'], True, '2e-4'),
    'blade': ('cases/blade_spreading/scene.yaml', ['pa12_psd.csv'], False, '2e-4'),
}

CLASSES = ['unknown_key', 'wrong_type', 'out_of_range', 'missing_required', 'duplicate_key',
           'multi_document', 'malformed_yaml', 'override', 'particle_file', 'data_file',
           'resource', 'control']

OUTCOMES = ['ok', 'signal', 'timeout', 'exit1', 'exit_other', 'accepted_invalid',
            'message_without_file', 'message_without_line', 'rejected_valid', 'run_failed']

# One process, one MPI rank: no MPI transports to probe (halves the start-up time of pulvis)
SINGLETON_ENV = {'OMP_NUM_THREADS': '1', 'OMPI_MCA_ess_singleton_isolated': '1',
                 'OMPI_MCA_btl': 'self', 'OMPI_MCA_pml': 'ob1'}

SCENE = '{scene}'  # stands for the case's scene file name in expectations
ID = '@@'  # stands for the case's id (fz0042) in texts, file names, --set values, expectations


class Case:
    def __init__(self, cls, desc, base, text, sets=(), files=None, valid=False, expect=None,
                 copy_base_files=True):
        self.cls, self.desc, self.base = cls, desc, base
        self.text = text  # str or bytes: the scene file
        self.sets = list(sets)
        self.files = dict(files or {})  # name -> str | bytes | None (None: make a directory)
        self.valid = valid
        # what stderr must contain: a list of (name, need_line); name is a file name or, for
        # override cases, a --set key (then a list of alternatives)
        self.expect = expect if expect is not None else [(SCENE, True)]
        self.copy_base_files = copy_base_files
        self.id = None

    @property
    def name(self):
        return f'fz{self.id:04d}'


# ---------------------------------------------------------------------------------------------
# generation helpers

def dotted(path):
    return '.'.join(str(p) for p in path)


def typo(key, rng, avoid):
    """A misspelling of key that is no key of the scene."""
    for _ in range(50):
        op = rng.randrange(7)
        k = key
        if len(k) < 2 or op == 0:
            k = k + k[-1]  # double the last letter
        elif op == 1:
            i = rng.randrange(len(k) - 1)  # swap two neighbours
            k = k[:i] + k[i + 1] + k[i] + k[i + 2:]
        elif op == 2:
            i = rng.randrange(len(k))  # drop one
            k = k[:i] + k[i + 1:]
        elif op == 3:
            i = rng.randrange(len(k))  # double one
            k = k[:i] + k[i] + k[i:]
        elif op == 4:
            k = k[0].upper() + k[1:]  # keys are case-sensitive
        elif op == 5:
            k = k + 's'
        else:
            k = k.replace('_', '-') if '_' in k else k + '_'
        if k and k != key and k not in avoid and not k[0].isdigit():
            return k
    return key + 'xx'


def is_user_name(path):
    """Map keys that are names the user chose (materials), not keys of the format."""
    return (len(path) == 2 and path[0] == 'materials') or (
        len(path) == 3 and path[:2] == ('substrate', 'materials'))


def kind_of(v):
    if v.kind == 'map':
        return 'map'
    if v.kind == 'seq':
        if v.is_vector():
            return 'vector'
        if v.items and all(i.value.is_bool() for i in v.items):
            return 'bools'
        if v.items and all(i.value.is_number() for i in v.items):
            return 'numbers'
        return 'list'
    if v.is_bool():
        return 'bool'
    if v.is_number():
        return 'number'
    return 'string'


WRONG = {
    'number': [('{value: 1}', 'a map where a number belongs'),
               ('[1, 2]', 'a list where a number belongs'),
               ('abc', 'a string where a number belongs'),
               ('1.0e-3 m', 'a number with a unit (a string)')],
    'vector': [('5', 'a number where a vector belongs'),
               ('[1, 2]', 'a vector of 2 numbers'),
               ('[a, b, c]', 'a vector of strings'),
               ('{x: 0, y: 0, z: 0}', 'a map where a vector belongs'),
               ('[[0, 0, 0]]', 'a nested list where a vector belongs'),
               ('[0, 0, 0, 0]', 'a vector of 4 numbers')],
    'numbers': [('5', 'a number where a list belongs'), ('[a, b]', 'a list of strings'),
                ('{a: 1}', 'a map where a list belongs')],
    'bools': [('true', 'a scalar where a list of booleans belongs'),
              ('[1, 0, 1]', 'integers where booleans belong'),
              ('[maybe, no, perhaps]', 'words that are no booleans'),
              ('[true, true]', 'two booleans where three belong')],
    'bool': [('maybe', 'a word where a boolean belongs'), ('[true]', 'a list where a boolean belongs'),
             ('2', 'a number where a boolean belongs')],
    'string': [('[x]', 'a list where a string belongs'), ('{a: b}', 'a map where a string belongs')],
    'map': [('[1, 2]', 'a list where a map belongs'), ('5', 'a number where a map belongs'),
            ('text', 'a string where a map belongs')],
    'list': [('{a: 1}', 'a map where a list belongs'), ('5', 'a number where a list belongs')],
}


# ---------------------------------------------------------------------------------------------
# data files

def particle_csv(rows, header='x,y,z,r,vx,vy,vz'):
    return header + '\n' + ''.join(','.join(r) + '\n' for r in rows)


def lattice_rows():
    """108 spheres of radius 20 um on a 100 um lattice inside settle_box's domain (z from 0.1 mm)."""
    rows = []
    for k in range(3):
        for j in range(6):
            for i in range(6):
                rows.append([f'{50e-6 + 100e-6 * i:.6g}', f'{50e-6 + 100e-6 * j:.6g}',
                             f'{100e-6 + 100e-6 * k:.6g}', '2e-05', '0', '0', '0'])
    return rows


def cube_facets(lo, hi):
    """12 triangles of an axis-aligned box."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
         (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    quads = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (1, 2, 6, 5), (0, 4, 7, 3)]
    tris = []
    for a, b, c, d in quads:
        tris.append((v[a], v[b], v[c]))
        tris.append((v[a], v[c], v[d]))
    return tris


def stl_ascii(tris, name='cube'):
    out = [f'solid {name}']
    for t in tris:
        out += ['  facet normal 0 0 0', '    outer loop']
        out += [f'      vertex {p[0]:.6g} {p[1]:.6g} {p[2]:.6g}' for p in t]
        out += ['    endloop', '  endfacet']
    out.append(f'endsolid {name}')
    return '\n'.join(out) + '\n'


def stl_binary(tris, header=b'binary stl written by the pulvis fuzz suite', count=None):
    data = header.ljust(80, b' ')[:80] + struct.pack('<I', len(tris) if count is None else count)
    for t in tris:
        data += struct.pack('<3f', 0, 0, 0)
        for p in t:
            data += struct.pack('<3f', *p)
        data += struct.pack('<H', 0)
    return data


def msh_text(nodes=None, elements=None, fmt='2.2 0 8'):
    """A Gmsh 2.2 ASCII mesh of coupled_settle's plate: two hexahedra stacked in z from -0.5 mm to
    0, 0.6 mm square; physical volume 1, bottom face tag 5, top face tag 6."""
    if nodes is None:
        nodes = []
        k = 1
        for z in (-0.5e-3, -0.25e-3, 0.0):
            for x, y in ((0, 0), (0.6e-3, 0), (0.6e-3, 0.6e-3), (0, 0.6e-3)):
                nodes.append(f'{k} {x:.6g} {y:.6g} {z:.6g}')
                k += 1
    if elements is None:
        elements = ['1 5 2 1 1 1 2 3 4 5 6 7 8', '2 5 2 1 1 5 6 7 8 9 10 11 12',
                    '3 3 2 5 5 1 2 3 4', '4 3 2 6 6 9 10 11 12']
    return (f'$MeshFormat\n{fmt}\n$EndMeshFormat\n$Nodes\n{len(nodes)}\n' + '\n'.join(nodes) +
            f'\n$EndNodes\n$Elements\n{len(elements)}\n' + '\n'.join(elements) +
            '\n$EndElements\n')


# ---------------------------------------------------------------------------------------------

class Generator:
    def __init__(self, src, substrate):
        self.src = src
        self.rng = random.Random(SEED)
        self.cases = []
        self.texts = {}
        self.substrate = substrate
        for b, (path, _, has_sub, _) in BASES.items():
            if has_sub and not substrate:
                continue
            with open(os.path.join(src, path), encoding='utf-8') as f:
                self.texts[b] = f.read()
        self.all_keys = set()
        for t in self.texts.values():
            for p, _, _ in Y.walk(Y.parse(t)):
                self.all_keys.add(p[-1])

    def bases(self, *names):
        return [b for b in (names or BASES) if b in self.texts]

    def add(self, cls, desc, base, text, **kw):
        if base not in self.texts:
            return
        c = Case(cls, desc, base, text, **kw)
        c.id = len(self.cases) + 1
        self.cases.append(c)

    # --- edits with a description ---
    def setv(self, base, path, value, text=None):
        return Y.set_value(self.texts[base] if text is None else text, path, value)

    def ins(self, base, mpath, key, value, text=None):
        return Y.insert(self.texts[base] if text is None else text, mpath, key, value)

    def generate(self):
        for g in (self.gen_control, self.gen_unknown_key, self.gen_wrong_type,
                  self.gen_out_of_range, self.gen_missing_required, self.gen_duplicate_key,
                  self.gen_multi_document, self.gen_malformed_yaml, self.gen_override,
                  self.gen_particle_file, self.gen_data_file, self.gen_resource):
            g()
        return self.cases

    # ---- scenes with files -------------------------------------------------------------------
    def settle_with_particle_file(self, fname, base='settle'):
        t = self.texts[base]
        _, holder, _ = Y.lookup(Y.parse(t), ('particles', 0))
        temp = ', temperature: 393' if base == 'coupled' else ''
        mat = 'powder'
        return t[:holder.istart] + f'  - {{name: from_file, material: {mat}, file: {fname}{temp}}}\n' + \
            t[holder.iend:]

    def settle_with_templates(self, template_yaml, particles_extra=''):
        """settle_box with a `templates` section (YAML of its list items) and its particles clumps."""
        t = self.texts['settle']
        t = t.replace('particles:\n', 'templates:\n' + template_yaml + 'particles:\n', 1)
        t = t.replace('    material: powder\n', '    material: powder\n    templates: [t]\n', 1)
        return t

    def settle_with_body_file(self, fname):
        t = self.texts['settle']
        t = t.replace('particles:\n', 'templates:\n  - {name: dumbbell, spheres: [[-12e-6, 0, 0, '
                      '20e-6], [12e-6, 0, 0, 20e-6]]}\nparticles:\n', 1)
        _, holder, _ = Y.lookup(Y.parse(t), ('particles', 0))
        return t[:holder.istart] + ('  - {name: bodies, material: powder, templates: [dumbbell], '
                                    f'file: {fname}}}\n') + t[holder.iend:]

    def settle_with_stl(self, fname, extra=''):
        t = self.texts['settle']
        return Y.append_item(t, ('walls',), f'{{name: lid, type: mesh, file: {fname}, '
                                            f'material: plate{extra}}}')

    def coupled_with_gmsh(self, fname, materials='{steel: 1}', extra=''):
        t = self.texts['coupled']
        t = Y.set_value(t, ('substrate', 'mesh'), f'{{gmsh: {{file: {fname}, materials: '
                                                  f'{materials}}}{extra}}}')
        t = Y.set_value(t, ('substrate', 'boundaries', 0, 'faces'), '[5]')
        t = Y.rename_key(t, ('substrate', 'boundaries', 0, 'faces'), 'ids')
        t = Y.set_value(t, ('substrate', 'boundaries', 1, 'faces'), '[6]')
        t = Y.rename_key(t, ('substrate', 'boundaries', 1, 'faces'), 'ids')
        return t

    # ---- control: valid variants --------------------------------------------------------------
    def gen_control(self):
        C = 'control'
        for b in self.bases():
            self.add(C, f'{b}: the base scene unchanged', b, self.texts[b], valid=True)
        s = self.texts['settle']
        self.add(C, 'settle: CRLF line endings', 'settle', s.replace('\n', '\r\n'), valid=True)
        self.add(C, 'settle: a leading document marker ---', 'settle', '---\n' + s, valid=True)
        self.add(C, 'settle: a UTF-8 byte-order mark', 'settle', '\ufeff' + s, valid=True)
        self.add(C, 'settle: valid overrides', 'settle', s, valid=True,
                 sets=['time.end=0.01', 'particles.0.diameter.min=45e-6', 'gravity=[0, 0, -9.81]'])
        f = ID + '_particles.csv'
        self.add(C, 'settle: particles from a valid file (x,y,z,r,vx,vy,vz)', 'settle',
                 self.settle_with_particle_file(f), files={f: particle_csv(lattice_rows())},
                 valid=True)
        rows = [[r[0], r[1], r[2], '4e-05'] for r in lattice_rows()]
        self.add(C, 'settle: particles from a valid file (id column, d instead of r, comments)',
                 'settle', self.settle_with_particle_file(f),
                 files={f: '# written by hand\nid,x,y,z,d\n' + ''.join(
                     f'{k},{",".join(r)}\n' for k, r in enumerate(rows))}, valid=True)
        tf = ID + '_t.txt'
        self.add(C, 'settle: clumps from a valid template file', 'settle',
                 self.settle_with_templates(f'  - {{name: t, file: {tf}}}\n'),
                 files={tf: '# x y z r\n0 0 0 2e-5\n3e-5 0 0 2e-5\n'}, valid=True)
        stl = ID + '_lid.stl'
        cube = cube_facets((0.25e-3, 0.25e-3, 1.13e-3), (0.35e-3, 0.35e-3, 1.18e-3))
        self.add(C, 'settle: a mesh wall from a valid ASCII STL', 'settle',
                 self.settle_with_stl(stl), files={stl: stl_ascii(cube)}, valid=True)
        self.add(C, 'settle: a mesh wall from a valid binary STL whose header starts with "solid"',
                 'settle', self.settle_with_stl(stl),
                 files={stl: stl_binary(cube, header=b'solid binary after all')}, valid=True)
        bf = ID + '_bodies.csv'
        self.add(C, 'settle: clumps from a valid body file', 'settle', self.settle_with_body_file(bf),
                 files={bf: body_csv(body_rows())}, valid=True)
        if 'coupled' in self.texts:
            m = ID + '_plate.msh'
            self.add(C, 'coupled: the substrate from a valid Gmsh mesh', 'coupled',
                     self.coupled_with_gmsh(m), files={m: msh_text()}, valid=True)
            f = ID + '_particles.csv'
            self.add(C, 'coupled: particles from a valid file', 'coupled',
                     self.settle_with_particle_file(f, 'coupled'),
                     files={f: particle_csv(lattice_rows())}, valid=True)

    # ---- unknown keys -----------------------------------------------------------------------
    def gen_unknown_key(self):
        C = 'unknown_key'
        sample = {'settle': 20, 'coupled': 6, 'heated': 8, 'blade': 6}
        for b in self.bases():
            t = self.texts[b]
            paths = [p for p, _, _ in Y.walk(Y.parse(t)) if not is_user_name(p)]
            if sample[b] is not None:
                paths = self.rng.sample(paths, min(sample[b], len(paths)))
            for p in paths:
                new = typo(p[-1], self.rng, self.all_keys)
                self.add(C, f"{b}: '{dotted(p)}' misspelt '{new}'", b, Y.rename_key(t, p, new))
        extra = [('settle', (), 'colour', 'red'), ('settle', ('domain',), 'origin', '[0, 0, 0]'),
                 ('settle', ('materials', 'powder'), 'colour', 'grey'),
                 ('settle', ('particles', 0), 'shape', 'sphere'),
                 ('settle', ('phases', 'static'), 'when', 'never'),
                 ('settle', ('contact',), 'model', 'hertz'),
                 ('blade', ('walls', 1, 'motion', 0), 'acceleration', '[1, 0, 0]'),
                 ('coupled', ('substrate',), 'thickness', '0.5e-3'),
                 ('coupled', ('substrate', 'boundaries', 1), 'h', '10'),
                 ('coupled', ('coupling',), 'iterations', '5'),
                 ('heated', ('analysis',), 'roughness', '{x: [0, 1e-3]}'),
                 # keys of models the scene does not use (docs: refused, naming the model)
                 ('blade', ('materials', 'pa12'), 'twisting_friction', '0.3'),
                 ('blade', ('materials', 'pa12'), 'normal_stiffness', '1e3'),
                 ('settle', ('materials', 'powder'), 'rolling_friction', '0.1'),
                 ('settle', ('materials', 'powder'), 'damping_constant', '1e-5'),
                 # thermal keys in a scene without heat
                 ('blade', ('materials', 'pa12'), 'heat_capacity', '1200'),
                 ('settle', ('materials', 'powder'), 'thermal_conductivity', '0.2')]
        for b, mp, k, v in extra:
            if b in self.texts:
                self.add(C, f"{b}: an extra key '{dotted(mp + (k,))}: {v}'", b,
                         self.ins(b, mp, k, v))

    # ---- wrong types --------------------------------------------------------------------------
    def gen_wrong_type(self):
        C = 'wrong_type'
        sample = {'settle': 20, 'coupled': 6, 'heated': 8, 'blade': 6}
        for b in self.bases():
            t = self.texts[b]
            entries = [(p, v) for p, _, v in Y.walk(Y.parse(t))]
            if sample[b] is not None:
                entries = self.rng.sample(entries, min(sample[b], len(entries)))
            for p, v in entries:
                k = kind_of(v)
                new, why = self.rng.choice(WRONG[k])
                if p[-1] == 'title' and k == 'string':
                    new, why = '[a, b]', 'a list where the title string belongs'
                self.add(C, f'{b}: {dotted(p)}: {new}  ({why})', b, Y.set_value(t, p, new))
        specific = [
            ('settle', ('contact',), '[1, 2]', 'a list where the contact map belongs'),
            ('settle', ('materials',), '[powder, plate]', 'a list where the materials map belongs'),
            ('settle', ('particles',), '{name: powder}', 'a map where the particles list belongs'),
            ('settle', ('walls',), 'plate', 'a string where the walls list belongs'),
            ('settle', ('particles', 0, 'count'), '1.5', 'a fraction where an integer belongs'),
            ('settle', ('particles', 0, 'count'), '3e2x', 'a malformed number'),
            ('settle', ('particles', 0, 'seed'), '7.5', 'a fraction where an integer belongs'),
            ('settle', ('materials', 'powder', 'density'), '', 'null where a number is required'),
            ('settle', ('time', 'end'), '', 'null where a number is required'),
            ('settle', ('materials', 'powder', 'density'), '1,000', 'a number with a comma'),
            ('settle', ('pulvis',), '1.0.0', 'a version string where the integer 1 belongs'),
            ('settle', ('phases', 'static', 'stop'), 'no way', 'a phrase where a boolean belongs'),
            ('coupled', ('substrate', 'mesh', 'cells'), '[6, 6, 4.5]', 'a fraction in mesh.cells'),
            ('coupled', ('substrate', 'boundaries'), '{faces: [top], type: coupled}',
             'a map where the boundaries list belongs'),
            ('coupled', ('substrate', 'boundaries', 0, 'faces'), 'bottom',
             'a string where the list of faces belongs'),
            ('heated', ('substrate', 'lumped_mass'), 'maybe', 'a word where a boolean belongs'),
            ('heated', ('walls', 1, 'motion'), '{type: linear, velocity: [0.05, 0, 0]}',
             'a map where the motion list belongs'),
            ('heated', ('heat', 'gas'), '10', 'a number where the gas map belongs'),
            ('heated', ('analysis', 'boxes'), '{name: x}', 'a map where the boxes list belongs'),
            ('blade', ('walls', 1, 'motion', 0, 'velocity'), '0.05',
             'a number where the velocity vector belongs'),
            ('blade', ('particles', 0, 'diameter'), '56e-6', 'a number where the diameter map belongs'),
        ]
        for b, p, new, why in specific:
            if b in self.texts:
                self.add(C, f'{b}: {dotted(p)}: {new or "(null)"}  ({why})', b,
                         self.setv(b, p, new))
        if 'heated' in self.texts:
            self.add(C, 'heated: analysis.pictures: maybe  (a word where a boolean belongs)',
                     'heated', self.ins('heated', ('analysis',), 'pictures', 'maybe'))

    # ---- out of range -------------------------------------------------------------------------
    def gen_out_of_range(self):
        C = 'out_of_range'
        S = []  # (base, path, value)            set an existing key
        I = []  # (base, map path, key, value)   insert a key
        S += [('settle', ('pulvis',), v) for v in ('2', '0')]
        S += [('settle', ('domain', 'upper'), '[0, 0.6e-3, 1.2e-3]'),
              ('settle', ('domain', 'upper'), '[0.6e-3, 0.6e-3, -1.2e-3]'),
              ('settle', ('domain', 'lower'), '[0, 0, nan]'),
              ('settle', ('domain', 'upper'), '[.inf, 0.6e-3, 1.2e-3]'),
              ('settle', ('contact', 'normal'), 'hertzz'),
              ('settle', ('contact', 'damping'), 'viscous')]
        I += [('settle', ('contact',), 'max_overlap_fraction', v)
              for v in ('1.0', '0', '1e300', 'nan')]
        S += [('settle', ('materials', 'powder', 'density'), v)
              for v in ('0', 'nan')]
        S += [('settle', ('materials', 'powder', 'youngs_modulus'), v) for v in ('0', '-1e6')]
        S += [('settle', ('materials', 'powder', 'poisson_ratio'), v)
              for v in ('0.5', '-1')]
        S += [('settle', ('materials', 'powder', 'friction'), v) for v in ('-0.1',)]
        S += [('settle', ('materials', 'powder', 'restitution'), v) for v in ('0', '1.5')]
        S += [('settle', ('particles', 0, 'count'), v) for v in ('0', '1e300')]
        S += [('settle', ('particles', 0, 'material'), 'powdr'),
              ('settle', ('particles', 0, 'diameter', 'mean'), '0'),
              ('settle', ('particles', 0, 'diameter', 'std'), '-5e-6'),
              ('settle', ('particles', 0, 'diameter', 'min'), '70e-6'),
              ('settle', ('particles', 0, 'diameter', 'max'), '30e-6'),
              ('settle', ('particles', 0, 'diameter', 'distribution'), 'weibull'),
              ('settle', ('particles', 0, 'region', 'upper'), '[0.6e-3, 0.6e-3, 1.3e-3]'),
              ('settle', ('particles', 0, 'region', 'lower'), '[0, 0, -0.05e-3]'),
              ('settle', ('particles', 0, 'region', 'upper'), '[0.6e-3, 0.6e-3, 0.01e-3]'),
              ('settle', ('walls', 0, 'normal'), '[0, 0, 0]'),
              ('settle', ('walls', 0, 'normal'), '[0, 0, nan]'),
              ('settle', ('walls', 0, 'type'), 'sphere'),
              ('settle', ('walls', 0, 'material'), 'steel')]
        S += [('settle', ('time', 'end'), v) for v in ('0', '-1')]
        I += [('settle', ('particles', 0), 'attempts', '0'),
              ('settle', ('particles', 0, 'diameter'), 'unit', 'mm')]
        I += [('settle', ('time',), 'step', v) for v in ('0', '-1e-6', '1e-3')]
        I += [('settle', ('time',), 'rayleigh_fraction', v) for v in ('0', '0.31')]
        I += [('settle', ('time',), 'steps_per_contact', v) for v in ('9', 'many', 'nan')]
        I += [('settle', ('time',), 'max_speed', v) for v in ('-1',)]
        I += [('settle', (), 'neighbor', v) for v in ('{skin: -1e-6}',)]
        I += [('settle', ('phases',), 'settle', v)
              for v in ('{max_time: -1}', '{kinetic_energy_per_particle: nan}')]
        I += [('settle', (), 'gravity', v) for v in ('[0, 0, nan]',)]
        S += [('settle', ('output', 'interval'), v) for v in ('0', '-1e-3')]
        S += [('settle', ('output', 'vtk_interval'), v) for v in ('-0.02',)]
        # coupled (heat, substrate, coupling)
        S += [('coupled', ('heat', 'contact_radius_exponent'), 'nan'),
              ('coupled', ('materials', 'powder', 'heat_capacity'), '0'),
              ('coupled', ('materials', 'powder', 'thermal_conductivity'), '0'),
              ('coupled', ('materials', 'plate', 'thermal_conductivity'), '0'),
              ('coupled', ('particles', 0, 'temperature'), '0'),
              ('coupled', ('substrate', 'materials', 'steel', 'conductivity'), '0'),
              ('coupled', ('substrate', 'materials', 'steel', 'conductivity'), 'nan'),
              ('coupled', ('substrate', 'materials', 'steel', 'heat_capacity'), '-500'),
              ('coupled', ('substrate', 'mesh', 'cells'), '[0, 6, 4]'),
              ('coupled', ('substrate', 'mesh', 'cells'), '[100001, 6, 4]'),
              ('coupled', ('substrate', 'mesh', 'cells'), '[6, 6]'),
              ('coupled', ('substrate', 'mesh', 'upper'), '[0.6e-3, 0.6e-3, -0.5e-3]'),
              ('coupled', ('substrate', 'mesh', 'lower'), '[nan, 0, -0.5e-3]'),
              ('coupled', ('substrate', 'mesh', 'material'), 'stainless'),
              ('coupled', ('substrate', 'initial_temperature'), '0'),
              ('coupled', ('substrate', 'boundaries', 0, 'faces'), '[front]'),
              ('coupled', ('substrate', 'boundaries', 0, 'type'), 'robin'),
              ('coupled', ('substrate', 'boundaries', 0, 'temperature'), '0'),
              ('coupled', ('substrate', 'boundaries', 1, 'faces'), '[bottom]'),
              ('coupled', ('coupling', 'wall'), 'plat'),
              ('coupled', ('coupling', 'macro_step'), '0'),
              ('coupled', ('coupling', 'macro_step'), 'nan'),
              ('coupled', ('coupling', 'macro_step'), 'automatic'),
              ('coupled', ('walls', 0, 'point'), '[0, 0, 1e-4]'),
              ('coupled', ('walls', 0, 'normal'), '[1, 0, 0]')]
        I += [('coupled', ('substrate', 'mesh'), 'global_refinements', v) for v in ('7',)]
        I += [('coupled', ('substrate', 'mesh'), 'top_refinement', v)
              for v in ('{levels: 0, depth: 1e-4}', '{levels: 9, depth: 1e-4}',
                        '{levels: 1, depth: 0}', '{levels: 1, depth: -1e-4}')]
        I += [('coupled', ('substrate',), 'degree', v) for v in ('3',)]
        I += [('coupled', ('substrate',), 'time', v)
              for v in ('{scheme: forward_euler}', '{step: -1e-3}')]
        I += [('coupled', ('substrate',), 'solver', v)
              for v in ('{tolerance: 1e-2}', '{newton_tolerance: 0.1}',
                        '{max_newton_iterations: 201}')]
        I += [('coupled', ('substrate', 'boundaries', 1), 'convection', v)
              for v in ('{h: -10, gas_temperature: 393}', '{h: 10, gas_temperature: 0}')]
        I += [('coupled', ('substrate', 'boundaries', 1), 'radiation', v)
              for v in ('{emissivity: 1.5, background_temperature: 393}',
                        '{emissivity: 0.8, background_temperature: -1}')]
        I += [('coupled', ('substrate', 'boundaries', 0), 'flux', '100'),
              ('coupled', ('substrate', 'boundaries', 0), 'schedule',
               '{times: [0, 1], temperatures: [393, 430]}'),
              ('coupled', ('coupling',), 'macro_step_fraction', '0'),
              ('coupled', ('coupling',), 'macro_step_fraction', '1.5'),
              ('coupled', ('coupling',), 'scheme', 'semi_implicit'),
              ('coupled', ('walls', 0), 'temperature', '400')]
        # heated
        S += [('heated', ('heat', 'gas', 'temperature'), '0'),
              ('heated', ('heat', 'gas', 'h'), '-10'),
              ('heated', ('heat', 'radiation', 'background_temperature'), '0'),
              ('heated', ('heat', 'softening', 'alpha'), '0'),
              ('heated', ('heat', 'softening', 'melting_temperature'), '-451'),
              ('heated', ('heat', 'softening', 'width'), '0'),
              ('heated', ('contact', 'max_overlap_fraction'), '1.0'),
              ('heated', ('contact', 'rolling'), 'rolling_resistance'),
              ('heated', ('materials', 'pa12', 'emissivity'), '1.5'),
              ('heated', ('materials', 'pa12', 'real_youngs_modulus'), '0'),
              ('heated', ('materials', 'pa12', 'restitution_diameter'), '-56e-6'),
              ('heated', ('particles', 0, 'bulk_volume'), '0'),
              ('heated', ('particles', 0, 'diameter', 'unit'), 'mm'),
              ('heated', ('particles', 0, 'diameter', 'basis'), 'mass'),
              ('heated', ('particles', 0, 'diameter', 'min'), '200e-6'),
              ('heated', ('particles', 0, 'diameter', 'distribution'), 'tabel'),
              ('heated', ('substrate', 'mesh', 'blocks', 0, 'material'), 'pa13'),
              ('heated', ('substrate', 'mesh', 'blocks', 0, 'upper'), '[0.75e-3, 0.75e-3, 0]'),
              ('heated', ('substrate', 'mesh', 'top_refinement', 'levels'), '0'),
              ('heated', ('substrate', 'mesh', 'top_refinement', 'levels'), '9'),
              ('heated', ('substrate', 'mesh', 'top_refinement', 'depth'), '0'),
              ('heated', ('substrate', 'materials', 'pa12_fused', 'initial_temperature'), '-420'),
              ('heated', ('substrate', 'boundaries', 1, 'convection', 'h'), '-10'),
              ('heated', ('substrate', 'boundaries', 1, 'convection', 'gas_temperature'), '0'),
              ('heated', ('substrate', 'boundaries', 1, 'radiation', 'emissivity'), '1.5'),
              ('heated', ('substrate', 'boundaries', 1, 'radiation', 'background_temperature'),
               '0'),
              ('heated', ('analysis', 'packing', 'x'), '[2.0e-3, 0.0]'),
              ('heated', ('analysis', 'packing', 'bins'), '0'),
              ('heated', ('analysis', 'packing', 'height'), '0'),
              ('heated', ('analysis', 'boxes', 0, 'upper'), '[0.75e-3, 0.75e-3, 100e-6]'),
              ('heated', ('analysis', 'boxes', 0, 'lower'), '[0.75e-3, 0, -1]'),
              ('heated', ('analysis', 'surface', 'x'), '[1.9e-3, 0.1e-3]'),
              ('heated', ('analysis', 'structure', 'height'), '0'),
              ('heated', ('analysis', 'structure', 'x'), '[0.1e-3, 9e-3]'),
              ('heated', ('walls', 1, 'motion', 0, 'type'), 'slide'),
              ('heated', ('walls', 1, 'motion', 0, 'velocity'), '[nan, 0, 0]'),
              ('heated', ('walls', 1, 'motion', 0, 'start'), 'nan'),
              ('heated', ('walls', 1, 'lower'), '[0.0, -0.1e-3, 0.1e-3]'),
              ('heated', ('coupling', 'scheme'), 'implicitt'),
              ('heated', ('phases', 'settle', 'max_time'), '-0.08')]
        I += [('heated', ('heat', 'softening'), 'minimum_fraction', v) for v in ('0', '1', '1.5')]
        I += [('heated', ('analysis', 'surface'), 'nodes_per_diameter', v) for v in ('3', '201')]
        I += [('heated', ('analysis', 'surface'), 'bins', '0')]
        I += [('heated', ('coupling',), k, v) for k, v in
              (('relaxation', 'linear'), ('relaxation_factor', '1.5'), ('tolerance', '0'),
               ('max_iterations', '0'), ('max_iterations', '1001'), ('record_limit', '0'))]
        # blade
        S += [('blade', ('contact', 'max_overlap_fraction'), '1.0'),
              ('blade', ('materials', 'steel', 'restitution'), '1.01'),
              ('blade', ('particles', 0, 'diameter', 'min'), '200e-6'),
              ('blade', ('particles', 0, 'region', 'upper'), '[7e-3, 0.75e-3, 1.8e-3]'),
              ('blade', ('particles', 0, 'region', 'lower'), '[-0.2e-3, 0.0, 0.0]'),
              ('blade', ('particles', 0, 'bulk_volume'), '0'),
              ('blade', ('walls', 1, 'motion', 0, 'velocity'), '[nan, 0, 0]'),
              ('blade', ('walls', 1, 'motion', 0, 'stop'), 'nan'),
              ('blade', ('walls', 1, 'type'), 'cube'),
              ('blade', ('walls', 1, 'upper'), '[-0.3e-3, 0.85e-3, 2.3e-3]'),
              ('blade', ('walls', 0, 'material'), 'iron'),
              ('blade', ('time', 'step'), '1e-3'),
              ('blade', ('domain', 'periodic'), '[false, true, false, true]')]
        I += [('blade', ('time',), 'rayleigh_fraction', '0.31'),
              ('blade', ('particles', 0), 'temperature', '393')]
        for b, p, v in S:
            if b in self.texts:
                self.add(C, f'{b}: {dotted(p)}: {v}', b, self.setv(b, p, v))
        for b, mp, k, v in I:
            if b in self.texts:
                self.add(C, f'{b}: {dotted(mp + (k,))}: {v} (added)', b, self.ins(b, mp, k, v))
        # combinations
        t = self.setv('settle', ('domain', 'upper'), '[0.1e-3, 0.6e-3, 1.2e-3]')
        t = self.setv('settle', ('particles', 0, 'region', 'upper'), '[0.1e-3, 0.6e-3, 1.1e-3]', t)
        t = self.setv('settle', ('particles', 0, 'count'), '20', t)
        self.add(C, 'settle: periodic length 0.1 mm below twice the interaction range '
                 '(2 d_max + skin = 0.13 mm)', 'settle', t)
        if 'coupled' in self.texts:
            t = self.setv('coupled', ('substrate', 'boundaries', 0, 'temperature'),
                          '430, schedule: {times: [1, 0], temperatures: [393, 430]}')
            t = Y.delete(t, ('substrate', 'boundaries', 0, 'temperature'))
            self.add(C, 'coupled: a Dirichlet schedule whose times decrease', 'coupled', t)
            t = self.setv('coupled', ('substrate', 'boundaries', 0, 'temperature'),
                          '430, schedule: {times: [0, 1, 2], temperatures: [393, 430]}')
            t = Y.delete(t, ('substrate', 'boundaries', 0, 'temperature'))
            self.add(C, 'coupled: a Dirichlet schedule with 3 times and 2 temperatures', 'coupled',
                     t)
            t = self.ins('coupled', ('coupling',), 'scheme', 'implicit')
            t = self.ins('coupled', ('coupling',), 'relaxation_factor', '0', t)
            self.add(C, 'coupled: implicit scheme with relaxation_factor 0', 'coupled', t)
        # files named by scenes: scale and offset out of range
        stl = ID + '_lid.stl'
        cube = stl_ascii(cube_facets((0.25e-3, 0.25e-3, 1.13e-3), (0.35e-3, 0.35e-3, 1.18e-3)))
        for extra in (', scale: 0', ', scale: -1', ', scale: nan', ', offset: [nan, 0, 0]',
                      ', offset: [0, 0]'):
            self.add(C, f'settle: a mesh wall with{extra[1:]}', 'settle',
                     self.settle_with_stl(stl, extra), files={stl: cube})
        tf = ID + '_t.txt'
        for extra in ('scale: 0', 'scale: -1', 'tolerance: 0.2', 'tolerance: 1e-7'):
            self.add(C, f'settle: a clump template with {extra}', 'settle',
                     self.settle_with_templates(f'  - {{name: t, file: {tf}, {extra}}}\n'),
                     files={tf: '0 0 0 2e-5\n3e-5 0 0 2e-5\n'})
        self.add(C, 'settle: a particles entry naming a template that does not exist', 'settle',
                 self.settle_with_templates('  - {name: q, spheres: [[0, 0, 0, 2e-5]]}\n'))
        # Whatever run refuses, check refuses first (issue 36): a fill region lower than the
        # clumps it must hold (a dumbbell 70 um across in a region 50 um high), and clumps
        # whose bulk volume exceeds the 60 % of the region their insertion can take.
        dumbbell = '  - {name: t, spheres: [[-1.5e-5, 0, 0, 2e-5], [1.5e-5, 0, 0, 2e-5]]}\n'
        self.add(C, 'settle: a clump template of sub-spheres 1e-200 m', 'settle',
                 self.settle_with_templates('  - {name: t, spheres: [[0, 0, 0, 1e-200], '
                                            '[1e-201, 0, 0, 1e-200]]}\n'))
        self.add(C, 'settle: a clump region lower than its clumps', 'settle',
                 self.settle_with_templates(dumbbell).replace(
                     'upper: [0.6e-3, 0.6e-3, 1.1e-3]', 'upper: [0.6e-3, 0.6e-3, 0.1e-3]', 1))
        self.add(C, 'settle: clumps of a bulk volume of 65 % of their region', 'settle',
                 self.settle_with_templates(dumbbell).replace('count: 300',
                                                              'bulk_volume: 2.457e-10', 1))
        self.add(C, 'settle: template fractions {t: -1}', 'settle',
                 self.settle_with_templates('  - {name: t, spheres: [[0, 0, 0, 2e-5]]}\n').replace(
                     'templates: [t]', 'templates: {t: -1}'))

    # ---- missing required ---------------------------------------------------------------------
    def gen_missing_required(self):
        C = 'missing_required'
        R = {
            'settle': [('domain',), ('domain', 'lower'), ('domain', 'upper'), ('materials',),
                       ('materials', 'powder', 'density'), ('materials', 'plate', 'youngs_modulus'),
                       ('particles',), ('particles', 0, 'material'), ('particles', 0, 'region'),
                       ('particles', 0, 'region', 'lower'), ('particles', 0, 'region', 'upper'),
                       ('particles', 0, 'count'), ('particles', 0, 'diameter'),
                       ('particles', 0, 'diameter', 'distribution'),
                       ('particles', 0, 'diameter', 'mean'), ('particles', 0, 'diameter', 'std'),
                       ('walls', 0, 'type'), ('walls', 0, 'point'), ('walls', 0, 'normal'),
                       ('walls', 0, 'material'), ('time',), ('time', 'end')],
            'coupled': [('coupling',), ('coupling', 'wall'), ('heat',),
                        ('particles', 0, 'temperature'), ('materials', 'powder', 'heat_capacity'),
                        ('materials', 'plate', 'thermal_conductivity'),
                        ('substrate', 'materials'), ('substrate', 'materials', 'steel', 'conductivity'),
                        ('substrate', 'materials', 'steel', 'heat_capacity'),
                        ('substrate', 'mesh', 'lower'), ('substrate', 'mesh', 'cells'),
                        ('substrate', 'mesh', 'material'), ('substrate', 'boundaries', 0, 'faces'),
                        ('substrate', 'boundaries', 0, 'temperature')],
            'heated': [('heat', 'gas', 'temperature'), ('heat', 'gas', 'h'),
                       ('heat', 'softening', 'alpha'), ('materials', 'pa12', 'emissivity'),
                       ('materials', 'pa12', 'restitution_diameter'),
                       ('materials', 'steel', 'thermal_conductivity'),
                       ('particles', 0, 'temperature'), ('walls', 1, 'motion', 0, 'velocity'),
                       ('walls', 1, 'motion', 0, 'type'),
                       ('substrate', 'mesh', 'blocks', 0, 'material'),
                       ('substrate', 'mesh', 'top_refinement', 'depth'),
                       ('substrate', 'boundaries', 1, 'faces'),
                       ('substrate', 'boundaries', 1, 'convection', 'h'),
                       ('substrate', 'boundaries', 1, 'radiation', 'emissivity'),
                       ('analysis', 'packing', 'x'), ('analysis', 'boxes', 0, 'name'),
                       ('analysis', 'surface', 'x'), ('analysis', 'structure', 'height')],
            'blade': [('walls', 1, 'motion', 0, 'velocity'), ('walls', 0, 'normal'),
                      ('walls', 1, 'lower'), ('materials', 'steel', 'restitution_diameter'),
                      ('particles', 0, 'diameter', 'file'), ('particles', 0, 'bulk_volume')],
        }
        for b in self.bases():
            for p in R[b]:
                self.add(C, f'{b}: {dotted(p)} removed', b, Y.delete(self.texts[b], p))
        extra = [('settle', ('walls', 0), 'a wall with only a name'),
                 ('settle', ('materials', 'powder'), 'the material the particles name')]
        for b, p, what in extra:
            t = self.texts[b]
            if p == ('walls', 0):
                t = Y.set_value(t, p, '{name: plate}')
            else:
                t = Y.delete(t, p)
            self.add(C, f'{b}: {what} ({dotted(p)})', b, t)
        self.add(C, 'settle: an empty materials map', 'settle',
                 self.setv('settle', ('materials',), '{}'))
        if 'coupled' in self.texts:
            self.add(C, 'coupled: an empty substrate materials map', 'coupled',
                     self.setv('coupled', ('substrate', 'materials'), '{}'))
            t = self.texts['coupled']
            t = Y.delete(t, ('substrate', 'boundaries', 1, 'faces'))
            self.add(C, 'coupled: the coupled boundary without faces or ids', 'coupled', t)

    # ---- duplicate keys -----------------------------------------------------------------------
    def gen_duplicate_key(self):
        C = 'duplicate_key'
        D = [('settle', ('time',), 'end', '-1'), ('settle', ('time',), 'end', '0.04'),
             ('settle', ('domain',), 'lower', '[0, 0, nan]'),
             ('settle', ('materials', 'powder'), 'density', '-5'),
             ('settle', ('materials', 'powder'), 'density', '1000'),
             ('settle', ('materials',), 'powder', '{density: -1, youngs_modulus: 1.0e6}'),
             ('settle', ('particles', 0), 'count', '0'),
             ('settle', ('contact',), 'normal', 'bogus'),
             ('settle', ('walls', 0), 'normal', '[0, 0, 0]'),
             ('settle', (), 'time', '{end: -1}'),
             ('coupled', ('substrate', 'materials'), 'steel',
              '{conductivity: -1, density: 8000, heat_capacity: 500}'),
             ('coupled', ('substrate', 'mesh'), 'cells', '[0, 0, 0]'),
             ('coupled', ('coupling',), 'wall', 'nowall'),
             ('coupled', (), 'substrate', '{}'),
             ('heated', ('heat', 'gas'), 'h', '-10'),
             ('heated', ('materials',), 'pa12', '{density: -1, youngs_modulus: 1}'),
             ('heated', ('substrate', 'mesh', 'top_refinement'), 'levels', '99'),
             ('heated', ('analysis', 'packing'), 'bins', '0'),
             ('blade', ('materials',), 'steel', '{density: 0, youngs_modulus: 2.0e11}'),
             ('blade', ('walls', 1, 'motion', 0), 'velocity', '[nan, 0, 0]'),
             ('blade', ('particles', 0, 'diameter'), 'file', 'missing.csv'),
             ('blade', ('contact',), 'max_overlap_fraction', '2')]
        for b, mp, k, v in D:
            if b not in self.texts:
                continue
            t = self.texts[b]
            t = Y.insert(t, mp, k, v, after=k)
            self.add(C, f'{b}: {dotted(mp + (k,))} given twice, the second {v}', b, t)
        # names that must differ
        self.add(C, 'settle: a second wall named plate', 'settle',
                 Y.append_item(self.texts['settle'], ('walls',),
                               '{name: plate, type: plane, point: [0, 0, 1.2e-3], '
                               'normal: [0, 0, -1], material: plate}'))
        if 'blade' in self.texts:
            self.add(C, 'blade: the blade wall renamed plate (two walls named plate)', 'blade',
                     self.setv('blade', ('walls', 1, 'name'), 'plate'))
        if 'heated' in self.texts:
            self.add(C, 'heated: two analysis boxes named over_part', 'heated',
                     self.setv('heated', ('analysis', 'boxes', 1, 'name'), 'over_part'))
        if 'coupled' in self.texts:
            self.add(C, 'coupled: a second boundary condition for the top face', 'coupled',
                     Y.append_item(self.texts['coupled'], ('substrate', 'boundaries'),
                                   '{faces: [top], type: insulated}'))
        self.add(C, 'settle: two clump templates named t', 'settle',
                 self.settle_with_templates('  - {name: t, spheres: [[0, 0, 0, 2e-5]]}\n'
                                            '  - {name: t, spheres: [[0, 0, 0, -2e-5]]}\n'))

    # ---- multiple documents -------------------------------------------------------------------
    def gen_multi_document(self):
        C = 'multi_document'
        for b in self.bases():
            t = self.texts[b]
            self.add(C, f'{b}: a second document with time.end -1', b, t + '---\ntime: {end: -1}\n')
            self.add(C, f'{b}: the scene twice, as two documents', b, t + '---\n' + t)
            if b != 'settle':
                continue
            self.add(C, f'{b}: a second document with an unknown key', b, t + '---\njunk: 1\n')
            self.add(C, f'{b}: a document end marker, then more text', b, t + '...\n---\nfoo: 1\n')
        self.add(C, 'settle: a second document that is only a scalar', 'settle',
                 self.texts['settle'] + '--- 5\n')

    # ---- malformed YAML -----------------------------------------------------------------------
    def gen_malformed_yaml(self):
        C = 'malformed_yaml'
        for b in self.bases():
            t = self.texts[b]
            root = Y.parse(t)
            # a nested block key to damage: the first block entry of the `time` map
            _, e, _ = Y.lookup(root, ('time', 'end'))
            ls = t.rfind('\n', 0, e.kstart) + 1
            self.add(C, f'{b}: a tab indents time.end', b, t[:ls] + '\t' + t[e.kstart:])
            _, e1, _ = Y.lookup(root, ('domain', 'lower'))
            ls1 = t.rfind('\n', 0, e1.kstart) + 1
            self.add(C, f'{b}: domain.lower indented one column deeper than domain.upper', b,
                     t[:ls1] + ' ' + t[ls1:])
            _, e2, _ = Y.lookup(root, ('domain', 'upper'))
            ls2 = t.rfind('\n', 0, e2.kstart) + 1
            self.add(C, f'{b}: domain.upper indented one column less than domain.lower', b,
                     t[:ls2] + t[ls2 + 1:])
            _, _, v = Y.lookup(root, ('domain', 'lower'))
            self.add(C, f'{b}: domain.lower without its closing bracket', b,
                     t[:v.end - 1] + t[v.end:])
            _, _, v = Y.lookup(root, ('walls', 0, 'normal'))
            self.add(C, f'{b}: an opening bracket too many in walls[0].normal', b,
                     t[:v.start] + '[' + t[v.start:])
            _, _, v = Y.lookup(root, ('time', 'end'))
            if b != 'settle':
                continue
            self.add(C, f'{b}: NUL and invalid UTF-8 bytes inside time.end', b,
                     (t[:v.end] + '\x00').encode() + b'\xff\xfe\x01' + t[v.end:].encode())
            junk = bytes(self.rng.randrange(256) for _ in range(64))
            self.add(C, f'{b}: 64 random bytes appended', b, t.encode() + b'\n' + junk)
            self.add(C, f'{b}: a value that is a mapping value too (end: {v.text}: 5)', b,
                     t[:v.end] + ': 5' + t[v.end:])
            self.add(C, f'{b}: an undefined alias as time.end', b, Y.set_value(t, ('time', 'end'),
                                                                                '*undefined'))
            cut = len(t) * 3 // 5
            self.add(C, f'{b}: the file cut at 60 % of its length (offset {cut})', b, t[:cut])
            self.add(C, f'{b}: a stray closing brace on a line of its own', b,
                     t[:ls] + '}\n' + t[ls:])
        s = self.texts['settle']
        self.add(C, 'settle: an unclosed quote in the title', 'settle',
                 s.replace('title: settle test', 'title: "settle test'))
        self.add(C, 'settle: a flow map without a comma between entries', 'settle',
                 s.replace('{density: 1000, youngs_modulus', '{density: 1000 youngs_modulus', 1))
        self.add(C, 'settle: a flow map without its closing brace', 'settle',
                 s.replace('restitution: 0.3}\n  plate', 'restitution: 0.3\n  plate', 1))
        self.add(C, 'settle: invalid UTF-8 inside a key', 'settle',
                 s.encode().replace(b'  damping:', b'  damp\xffing:', 1))
        self.add(C, 'settle: a UTF-16 byte-order mark before UTF-8 text', 'settle',
                 b'\xff\xfe' + s.encode())
        self.add(C, 'settle: a list item at the level of its key\'s siblings mixed with a key',
                 'settle', s.replace('walls:\n  - {', 'walls:\n  oops: 1\n  - {', 1))
        self.add(C, 'settle: the scene is a list, not a map', 'settle',
                 '- ' + s.replace('\n', '\n  ').rstrip() + '\n')
        self.add(C, 'settle: the scene is a single scalar', 'settle', 'hello\n')
        self.add(C, 'settle: an empty file', 'settle', '', expect=[(SCENE, False)])
        self.add(C, 'settle: only comments', 'settle', '# nothing here\n# at all\n',
                 expect=[(SCENE, False)])
        self.add(C, 'settle: only NUL bytes', 'settle', b'\x00' * 100)
        self.add(C, 'settle: a value nested 3000 lists deep', 'settle',
                 s.replace('title: settle test', 'title: settle test\nextra: ' + '[' * 3000 +
                           ']' * 3000, 1))

    # ---- --set overrides ----------------------------------------------------------------------
    def gen_override(self):
        C = 'override'
        O = [
            # bad paths
            ('settle', 'particles.x=1', 'particles.x'),
            ('settle', 'title.x=1', 'title.x'),
            ('settle', 'a.b.c=1', 'a.b.c'),
            ('settle', 'particles.5.count=10', 'particles.5.count'),
            ('settle', 'walls.-1.name=x', 'walls.-1.name'),
            ('settle', 'domain.lower.3=0', 'domain.lower.3'),
            ('settle', 'domain.lower.x=1', 'domain.lower.x'),
            ('settle', 'time.end.x=1', 'time.end.x'),
            ('settle', 'materials.0.density=5', 'materials.0'),  # a new material named 0
            ('settle', 'particles.0.diameter.mean.x=1', 'particles.0.diameter.mean.x'),
            ('settle', 'time..end=1', 'time..end'),
            ('settle', '.time.end=1', '.time.end'),
            ('settle', 'particles.99999999999999999999.count=1', 'particles.99999999999999999999'),
            ('settle', 'time.ed=1', 'time.ed'),
            ('settle', 'contact.normall=hertz', 'contact.normall'),
            ('settle', 'particles.0.colour=red', 'particles.0.colour'),
            # no key, no '='
            ('settle', 'time.end', 'time.end'),
            ('settle', '=5', '=5'),
            ('settle', '', '--set'),
            # values that are not YAML
            ('settle', 'time.end=[1,', 'time.end'),
            ('settle', 'time.end={', 'time.end'),
            ('settle', 'time.end="abc', 'time.end'),
            ('settle', 'domain.lower=[0, 0,', 'domain.lower'),
            ('settle', 'materials.powder.density=: :', 'materials.powder.density'),
            ('settle', 'time.end=\x01\x02', 'time.end'),
            ('settle', 'time.end={a: 1, a: 2}', 'time.end'),
            # bad values
            ('settle', 'time.end=-1', 'time.end'),
            ('settle', 'time.end=', 'time.end'),
            ('settle', 'time.end=1e-3mm', 'time.end'),
            ('settle', 'contact.normal=bogus', 'contact.normal'),
            ('settle', 'materials.powder.density=-1', 'materials.powder.density'),
            ('settle', 'domain.upper=[0, 0, 0]', 'domain.upper'),
            ('settle', 'particles.0.count=1e300', 'particles.0.count'),
            ('settle', 'particles.0=5', 'particles.0'),
            ('settle', 'walls=5', 'walls'),
            ('settle', 'contact.max_overlap_fraction=1.0', 'contact.max_overlap_fraction'),
            ('settle', 'walls.0.normal.2=nan', 'walls.0.normal'),
            ('coupled', 'substrate.mesh.cells=[0, 0, 0]', 'substrate.mesh.cells'),
            ('coupled', 'coupling.wall=nowall', 'coupling.wall'),
            ('coupled', 'substrate.boundaries.5.type=coupled', 'substrate.boundaries.5.type'),
            ('coupled', 'substrate.mesh.global_refinements=99', 'substrate.mesh.global_refinements'),
            ('heated', 'heat.softening.alpha=0', 'heat.softening.alpha'),
            ('heated', 'walls.1.motion.0.velocity=[nan, 0, 0]', 'walls.1.motion.0.velocity'),
            ('heated', 'walls.1.motion.3.velocity=[1, 0, 0]', 'walls.1.motion.3.velocity'),
            ('heated', 'analysis.boxes.3.name=x', 'analysis.boxes.3.name'),
            ('blade', 'walls.1.motion.0.velocity=[0.05, 0]', 'walls.1.motion.0.velocity'),
            ('blade', 'particles.0.diameter.file=nonexistent.csv', 'particles.0.diameter.file'),
            ('blade', 'time.step=1e-3', 'time.step'),
        ]
        for b, s, key in O:
            if b not in self.texts:
                continue
            alts = [key, re.sub(r'\.(-?\d+)', r'[\1]', key)]
            self.add(C, f'{b}: --set {s!r}', b, self.texts[b], sets=[s], expect=[(alts, False)])
        # several overrides, the last one bad
        self.add(C, "settle: --set 'time.end=0.01' --set 'time.end=-1' (the last one wins, bad)",
                 'settle', self.texts['settle'], sets=['time.end=0.01', 'time.end=-1'],
                 expect=[(['time.end'], False)])

    # ---- particle files -----------------------------------------------------------------------
    def gen_particle_file(self):
        C = 'particle_file'
        f = ID + '_particles.csv'
        good = lattice_rows()

        def rows_with(k, col, value):
            r = [list(x) for x in good]
            r[k][col] = value
            return r

        F = []  # (description, file text, need_line)
        F += [('nan in x', particle_csv(rows_with(5, 0, 'nan')), True),
              ('inf radius', particle_csv(rows_with(7, 3, 'inf')), True),
              ('nan velocity', particle_csv(rows_with(11, 4, 'nan')), True),
              ("trailing junk '1.9e-3mm' in y", particle_csv(rows_with(3, 1, '1.9e-3mm')), True),
              ("trailing junk '2e-05abc' in r", particle_csv(rows_with(4, 3, '2e-05abc')), True),
              ("a unit '2e-05 m' in r", particle_csv(rows_with(4, 3, '2e-05 m')), True),
              ('an empty field', particle_csv(rows_with(6, 2, '')), True),
              ('a word as a value', particle_csv(rows_with(8, 0, 'left')), True),
              ('negative radius', particle_csv(rows_with(10, 3, '-2e-05')), True),
              ('zero radius', particle_csv(rows_with(10, 3, '0')), True),
              ('a row with more columns than the header',
               particle_csv([r + ['0'] if k == 13 else r for k, r in enumerate(good)]), True),
              ('a row with fewer columns than the header',
               particle_csv([r[:5] if k == 13 else r for k, r in enumerate(good)]), True),
              ('a decimal comma (1,5e-4) splitting a value',
               particle_csv(rows_with(2, 0, '1,5e-4')), True),
              ('a duplicate column x', particle_csv([r + [r[0]] for r in good],
                                                   'x,y,z,r,vx,vy,vz,x'), True),
              ('a duplicate column r with other values',
               particle_csv([r + ['9e-05'] for r in good], 'x,y,z,r,vx,vy,vz,r'), True),
              ('a header without r or d', particle_csv([r[:3] for r in good], 'x,y,z'), True),
              ('a header without z', particle_csv([r[:2] + r[3:4] for r in good], 'x,y,r'), True),
              ('an unknown column vw (a typo of vz)', particle_csv(good, 'x,y,z,r,vx,vy,vw'),
               True),
              ('r and d both given, inconsistent',
               particle_csv([r[:4] + ['1e-04'] for r in good], 'x,y,z,r,d'), True),
              ('a particle above the domain (z = 1.5 mm)',
               particle_csv(rows_with(20, 2, '1.5e-3')), True),
              ('a particle below the domain (z = -1 mm)',
               particle_csv(rows_with(21, 2, '-1e-3')), True),
              ('a particle larger than the domain (r = 1 m)',
               particle_csv(rows_with(22, 3, '1')), True),
              ('two particles at the same centre',
               particle_csv(good[:15] + [good[14]] + good[15:]), True),
              ('two particles overlapping by 60 % of a radius (max_overlap_fraction 0.5)',
               particle_csv(good + [[good[0][0], good[0][1], f'{100e-6 + 28e-6:.6g}', '2e-05',
                                     '0', '0', '0']]), True),
              ('a particle centred on the plate wall (z = 0)',
               particle_csv(rows_with(0, 2, '0')), True),
              ('a NUL byte in a row',
               particle_csv(good[:4]) + '\x00\x00,1,2\n' + ''.join(
                   ','.join(r) + '\n' for r in good[4:]), True),
              ('an empty file', '', False),
              ('the header only', 'x,y,z,r,vx,vy,vz\n', False),
              ('only comments', '# x,y,z,r\n# nothing\n', False),
              ('only blank lines', '\n\n  \n', False)]
        for desc, content, need_line in F:
            self.add(C, f'settle: a particle file with {desc}', 'settle',
                     self.settle_with_particle_file(f), files={f: content},
                     expect=[(f, need_line)])
        self.add(C, 'settle: a particle file that does not exist', 'settle',
                 self.settle_with_particle_file(ID + '_missing.csv'),
                 expect=[(ID + '_missing.csv', False), (SCENE, True)])
        self.add(C, 'settle: a particle file that is a directory', 'settle',
                 self.settle_with_particle_file(ID + '_dir.csv'), files={ID + '_dir.csv': None},
                 expect=[(ID + '_dir.csv', False)])
        self.add(C, 'settle: a particle file of random bytes', 'settle',
                 self.settle_with_particle_file(f),
                 files={f: bytes(self.rng.randrange(256) for _ in range(300))},
                 expect=[(f, False)])
        if 'coupled' in self.texts:
            self.add(C, 'coupled: a particle file with a nan radius', 'coupled',
                     self.settle_with_particle_file(f, 'coupled'),
                     files={f: particle_csv(rows_with(3, 3, 'nan'))}, expect=[(f, True)])
            self.add(C, 'coupled: a particle file with a particle below the plate', 'coupled',
                     self.settle_with_particle_file(f, 'coupled'),
                     files={f: particle_csv(rows_with(3, 2, '-5e-5'))}, expect=[(f, True)])
        # body files (clumps)
        bf = ID + '_bodies.csv'
        B = [('a zero quaternion', body_csv(body_rows(1, qw='0'))),
             ('a quaternion of norm 2', body_csv(body_rows(1, qw='2'))),
             ('an unknown template', body_csv(body_rows(2, template='triangle'))),
             ('nan in x', body_csv(body_rows(3, x='nan'))),
             ('a negative scale', body_csv(body_rows(4, scale='-1'))),
             ('trailing junk in z', body_csv(body_rows(5, z='1e-4m'))),
             ('a row with 15 columns', body_csv(body_rows(6, drop=True))),
             ('a wrong header', body_csv(body_rows(), header='id,x,y,z')),
             ('two bodies at the same place', body_csv(body_rows() + body_rows()[:1])),
             ('a body outside the domain', body_csv(body_rows(7, z='5e-3'))),
             ('a body 1e30 m away along the periodic x', body_csv(body_rows(8, x='1e30'))),
             ('a fractional id', body_csv([['2.5'] + r[1:] if k == 9 else r
                                           for k, r in enumerate(body_rows())]))]
        for desc, content in B:
            self.add(C, f'settle: a clump body file with {desc}', 'settle',
                     self.settle_with_body_file(bf), files={bf: content}, expect=[(bf, True)])
        self.add(C, 'settle: an empty clump body file', 'settle', self.settle_with_body_file(bf),
                 files={bf: ''}, expect=[(bf, False)])

    # ---- data files: size distributions, templates, STL, Gmsh ------------------------------
    def gen_data_file(self):
        C = 'data_file'
        # size distribution tables (blade and heated reference pa12_psd.csv)
        for b in self.bases('blade', 'heated'):
            with open(os.path.join(self.src, os.path.dirname(BASES[b][0]), 'pa12_psd.csv')) as fh:
                psd = fh.read()
            lines = psd.splitlines()
            first = next(i for i, ln in enumerate(lines) if ln[:1].isdigit())
            rows = [ln.split(',') for ln in lines[first:]]
            head = '\n'.join(lines[:first]) + '\n'

            def table(rs):
                return head + ''.join(','.join(r) + '\n' for r in rs)

            def mod(k, col, v):
                rs = [list(r) for r in rows]
                rs[k][col] = v
                return table(rs)

            def swap(k, col):
                rs = [list(r) for r in rows]
                rs[k][col], rs[k + 1][col] = rs[k + 1][col], rs[k][col]
                return table(rs)

            pf = ID + '_psd.csv'
            scene = self.setv(b, ('particles', 0, 'diameter', 'file'), pf)
            T = [('cumulative fractions that decrease', swap(6, 1), True),
                 ('diameters that decrease', swap(6, 0), True),
                 ('a fraction 1.5 between fractions in [0, 1]', mod(8, 1, '1.5'), True),
                 ('a last fraction 150 (neither a fraction nor percent)', mod(len(rows) - 1, 1,
                                                                               '150'), True),
                 ('a negative first diameter', mod(0, 0, '-20'), True),
                 ('a negative fraction', mod(1, 1, '-0.1'), True),
                 ('a nan fraction', mod(5, 1, 'nan'), True),
                 ('an inf diameter', mod(len(rows) - 1, 0, 'inf'), True),
                 ("trailing junk '55um' in a diameter", mod(7, 0, '55um'), True),
                 ('a row of words', table(rows[:4] + [['abc', 'def']] + rows[4:]), True),
                 ('a row without the fraction', table(rows[:4] + [[rows[4][0]]] + rows[5:]), True),
                 ('a row with three columns', table(rows[:4] + [rows[4] + ['7']] + rows[5:]), True),
                 ('all fractions zero', table([[r[0], '0'] for r in rows]), True),
                 ('a NUL byte in a row', table(rows[:3]) + '\x00\x00\n' + table(rows[3:])[
                     len(head):], True),
                 ('an empty file', '', False),
                 ('the header only', head, False)]
            if b == 'heated':
                T = [T[0], T[6], T[8], T[14]]
            for desc, content, need_line in T:
                self.add(C, f'{b}: a size distribution with {desc}', b, scene,
                         files={pf: content}, expect=[(pf, need_line)])
            self.add(C, f'{b}: a size distribution file that does not exist', b,
                     self.setv(b, ('particles', 0, 'diameter', 'file'), ID + '_nopsd.csv'),
                     expect=[(ID + '_nopsd.csv', False), (SCENE, True)])
        # clump template files
        tf = ID + '_t.txt'
        scene = self.settle_with_templates(f'  - {{name: t, file: {tf}}}\n')
        T = [('a negative radius', '0 0 0 2e-5\n3e-5 0 0 -2e-5\n', True),
             ('a zero radius', '0 0 0 2e-5\n3e-5 0 0 0\n', True),
             ('a nan centre', '0 0 0 2e-5\nnan 0 0 2e-5\n', True),
             ('an inf radius', '0 0 0 2e-5\n3e-5 0 0 inf\n', True),
             ('three numbers on a line', '0 0 0 2e-5\n3e-5 0 2e-5\n', True),
             ('five numbers on a line', '0 0 0 2e-5\n3e-5 0 0 2e-5 1\n', True),
             ("trailing junk '2e-5m'", '0 0 0 2e-5\n3e-5 0 0 2e-5m\n', True),
             ('a disconnected third sphere', '0 0 0 2e-5\n3e-5 0 0 2e-5\n3e-4 0 0 2e-5\n', True),
             ('random bytes', bytes(self.rng.randrange(256) for _ in range(200)), False),
             ('an empty file', '', False),
             ('only comments', '# x y z r\n# none\n', False)]
        for desc, content, need_line in T:
            self.add(C, f'settle: a clump template file with {desc}', 'settle', scene,
                     files={tf: content}, expect=[(tf, need_line)])
        self.add(C, 'settle: a clump template file that does not exist', 'settle', scene,
                 expect=[(tf, False), (SCENE, True)])
        # STL
        stl = ID + '_lid.stl'
        scene = self.settle_with_stl(stl)
        cube = cube_facets((0.25e-3, 0.25e-3, 1.13e-3), (0.35e-3, 0.35e-3, 1.18e-3))
        good = stl_ascii(cube)
        gl = good.splitlines(keepends=True)
        vline = next(i for i, ln in enumerate(gl) if 'vertex' in ln)
        T = [('a vertex with two coordinates', ''.join(
            gl[:vline] + ['      vertex 0.00025 0.00025\n'] + gl[vline + 1:]), True),
             ('a nan coordinate', ''.join(gl[:vline] + ['      vertex nan 0.00025 0.00113\n'] +
                                          gl[vline + 1:]), True),
             ('an inf coordinate', ''.join(gl[:vline] + ['      vertex inf 0.00025 0.00113\n'] +
                                           gl[vline + 1:]), True),
             ("trailing junk '0.00113mm'", ''.join(
                 gl[:vline] + ['      vertex 0.00025 0.00025 0.00113mm\n'] + gl[vline + 1:]), True),
             ('four vertices in a loop', ''.join(gl[:vline] + [gl[vline]] + gl[vline:]), True),
             ('the file cut inside a facet', ''.join(gl[:vline + 2]), True),
             ('no endsolid', ''.join(gl[:-1]), True),
             ('a facet without outer loop', ''.join(gl[:vline - 1] + gl[vline:]), True),
             ('no facets', 'solid empty\nendsolid empty\n', False),
             ('only degenerate triangles', stl_ascii([((0.3e-3, 0.3e-3, 1.15e-3),) * 3] * 4), False),
             ('text that is no STL', 'hello world\nthis is not a mesh\n', False),
             ('an empty file', '', False),
             ('binary, one record short of its triangle count', stl_binary(cube)[:-50], False),
             ('binary, a triangle count of 2^32-1', stl_binary(cube, count=0xFFFFFFFF), False),
             ('binary, a nan coordinate', stl_binary([((float('nan'), 0, 0.00113),) + cube[0][1:]] +
                                                     cube[1:]), False)]
        for desc, content, need_line in T:
            self.add(C, f'settle: an STL mesh wall with {desc}', 'settle', scene,
                     files={stl: content}, expect=[(stl, need_line)])
        self.add(C, 'settle: an STL file that does not exist', 'settle', scene,
                 expect=[(stl, False), (SCENE, True)])
        # Gmsh
        if 'coupled' in self.texts:
            m = ID + '_plate.msh'
            scene = self.coupled_with_gmsh(m)
            good = msh_text()
            nodes = good.split('$Nodes\n')[1].split('$EndNodes')[0].splitlines()[1:]
            T = [('no $EndNodes', good.replace('$EndNodes\n', ''), True),
                 ('a node count larger than the nodes listed', good.replace('$Nodes\n12\n',
                                                                            '$Nodes\n13\n'), True),
                 ('an element naming node 99', good.replace('9 10 11 12\n$EndElements',
                                                            '9 10 11 99\n$EndElements'), True),
                 ('a nan coordinate', msh_text(nodes[:4] + ['5 nan 0 -0.00025'] + nodes[5:]), True),
                 ("trailing junk '0.0006mm'", msh_text(nodes[:1] + ['2 0.0006mm 0 -0.0005'] +
                                                       nodes[2:]), True),
                 ('an unknown element type 99', good.replace('1 5 2 1 1 ', '1 99 2 1 1 '), True),
                 ('a cell with a physical tag the scene has no material for',
                  good.replace('2 5 2 1 1 ', '2 5 2 3 3 '), True),
                 ('a degenerate hexahedron (all nodes one point)', msh_text(
                     ['%d 0 0 0' % k for k in range(1, 13)]), True),
                 ('a binary flag with ASCII content', good.replace('2.2 0 8', '2.2 1 8'), True),
                 ('an unknown format version', good.replace('2.2 0 8', '9.9 0 8'), True),
                 ('words where the nodes belong', good.replace(nodes[3], 'four five six seven'),
                  True),
                 ('random bytes', bytes(self.rng.randrange(256) for _ in range(300)), False),
                 ('an empty file', '', False)]
            for desc, content, need_line in T:
                self.add(C, f'coupled: a Gmsh substrate mesh with {desc}', 'coupled', scene,
                         files={m: content}, expect=[(m, need_line)])
            self.add(C, 'coupled: Gmsh materials naming tag -1', 'coupled',
                     self.coupled_with_gmsh(m, '{steel: -1}'), files={m: good})
            self.add(C, 'coupled: Gmsh materials naming tag 1.5', 'coupled',
                     self.coupled_with_gmsh(m, '{steel: 1.5}'), files={m: good})
            self.add(C, 'coupled: Gmsh materials naming an unknown material', 'coupled',
                     self.coupled_with_gmsh(m, '{iron: 1}'), files={m: good})
            self.add(C, 'coupled: a Gmsh file that does not exist', 'coupled', scene,
                     expect=[(m, False), (SCENE, True)])

    # ---- absurd resources -----------------------------------------------------------------
    def gen_resource(self):
        C = 'resource'
        R = [('settle', ('particles', 0, 'count'), '100000000', '10^8 particles in a 0.4 mm^3 region'),
             ('settle', ('time', 'end'), '1e300', 'time.end 1e300 s without a static stop'),
             ('settle', ('time', 'end'), '.inf', 'time.end infinite without a static stop'),
             ('blade', ('particles', 0, 'bulk_volume'), '1e-3', 'one litre of powder'),
             ('blade', ('particles', 0, 'bulk_volume'), '3e-9',
              '3 mm^3 of powder in a 3.5 mm^3 region'),
             ('coupled', ('substrate', 'mesh', 'cells'), '[400, 100, 200]',
              'a substrate of 8 million cells'),
             ('coupled', ('substrate', 'mesh', 'cells'), '[100000, 100000, 100000]',
              'a substrate of 10^15 cells'),
             ('heated', ('substrate', 'mesh', 'cells'), '[4000, 300, 8]',
              'a substrate of 9.6 million cells, refined twice at the top'),
]
        for b, p, v, why in R:
            if b in self.texts:
                self.add(C, f'{b}: {dotted(p)}: {v} ({why})', b, self.setv(b, p, v))
        I = [('settle', ('time',), 'step', '1e-300', 'time.step 1e-300 s'),
             ('coupled', ('substrate', 'mesh'), 'global_refinements', '6',
              '144 cells refined 6 times: 37.7 million cells'),
             ('coupled', ('substrate', 'mesh'), 'top_refinement', '{levels: 8, depth: 1}',
              'a top refinement of 8 levels over the whole plate'),
             ('heated', ('substrate', 'mesh'), 'global_refinements', '6',
              'the heated plate refined 6 times')]
        for b, mp, k, v, why in I:
            if b not in self.texts:
                continue
            self.add(C, f'{b}: {dotted(mp + (k,))}: {v} ({why})', b, self.ins(b, mp, k, v))
        # A billion laughs: nine levels of ten aliases each expand to 10^9 nodes (kMaxSceneNodes).
        bomb = ''.join(f'x{k}: &x{k} [' + ', '.join([f'*x{k - 1}'] * 10) + ']\n' for k in range(1, 10))
        if 'settle' in self.texts:
            self.add(C, 'settle: nested YAML aliases that expand to 10^9 nodes', 'settle',
                     'x0: &x0 lol\n' + bomb + self.texts['settle'])
        # A template whose union integration would take minutes: 300 sub-spheres on a random walk
        # of half a radius per step (each cut by about 60 others), refused with its cost estimate.
        rng = random.Random(7)
        walk, x = [], [0.0, 0.0, 0.0]
        for _ in range(300):
            walk.append(f'{x[0]:.6g} {x[1]:.6g} {x[2]:.6g} 1e-5\n')
            x = [v + rng.uniform(-5e-6, 5e-6) for v in x]
        tf = ID + '_blob.txt'
        self.add(C, 'settle: a clump template of 300 deeply overlapping sub-spheres', 'settle',
                 self.settle_with_templates(f'  - {{name: t, file: {tf}}}\n'),
                 files={tf: '# x y z r\n' + ''.join(walk)})
        self.add(C, 'settle: a 1 m domain filled with 10^8 particles', 'settle',
                 self.setv('settle', ('particles', 0, 'region', 'upper'), '[1, 1, 1]',
                           self.setv('settle', ('domain', 'upper'), '[1, 1, 1.2]',
                                     self.setv('settle', ('particles', 0, 'count'), '100000000'))))


def body_rows(k=None, qw='1', template='dumbbell', x=None, z=None, scale='1', drop=False):
    rows = []
    n = 0
    for kz in range(2):
        for j in range(4):
            for i in range(4):
                r = [str(n), 'dumbbell', f'{75e-6 + 150e-6 * i:.6g}', f'{75e-6 + 150e-6 * j:.6g}',
                     f'{150e-6 + 150e-6 * kz:.6g}', '1', '0', '0', '0', '0', '0', '0', '0', '0',
                     '0', '1']
                rows.append(r)
                n += 1
    if k is not None:
        r = rows[k]
        r[5] = qw
        r[1] = template
        if x is not None:
            r[2] = x
        if z is not None:
            r[4] = z
        r[15] = scale
        if drop:
            del r[-1]
    return rows


def body_csv(rows, header='id,template,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,scale'):
    return header + '\n' + ''.join(','.join(r) + '\n' for r in rows)


# ---------------------------------------------------------------------------------------------
# running

def materialize(case, src, root):
    d = os.path.join(root, case.name)
    os.makedirs(d, exist_ok=True)
    path, files, _, _ = BASES[case.base]
    if case.copy_base_files:
        for f in files:
            shutil.copy(os.path.join(src, os.path.dirname(path), f), d)
    sub = lambda s: s.replace(ID, case.name)  # noqa: E731
    for name, content in case.files.items():
        p = os.path.join(d, sub(name))
        if content is None:
            os.makedirs(p, exist_ok=True)
            continue
        with open(p, 'wb') as fh:
            fh.write(sub(content).encode() if isinstance(content, str) else content)
    scene = os.path.join(d, case.name + '.yaml')
    text = case.text
    with open(scene, 'wb') as fh:
        if isinstance(text, str):
            fh.write(sub(text).encode())
        else:
            fh.write(text.replace(ID.encode(), case.name.encode()))
    return d, scene


def run_cmd(cmd, cwd, timeout, mem_gb):
    """(returncode or None on timeout, stdout, stderr, seconds); a signal gives -N."""
    if mem_gb:
        cmd = ['/bin/sh', '-c', f'ulimit -v {int(mem_gb * 1024 * 1024)}; exec "$@"', 'sh'] + cmd
    env = dict(os.environ)
    for k, v in SINGLETON_ENV.items():
        env.setdefault(k, v)
    # isolated singletons share one session directory name: give each process its own
    session = tempfile.mkdtemp(prefix='fzmpi')
    env.setdefault('OMPI_MCA_orte_tmpdir_base', session)
    t0 = time.monotonic()
    try:
        p = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             stdin=subprocess.DEVNULL, start_new_session=True, env=env)
        try:
            out, err = p.communicate(timeout=timeout)
            rc = p.returncode
        except subprocess.TimeoutExpired:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            out, err = p.communicate()
            rc = None
    finally:
        shutil.rmtree(session, ignore_errors=True)
    return rc, out.decode(errors='replace'), err.decode(errors='replace'), time.monotonic() - t0


def first_line(s):
    """The first line of a message that says something (not a rule of dashes, not a bare
    'error:'), with the bare 'error:' kept in front."""
    head = ''
    for ln in s.splitlines():
        t = ln.strip()
        if not t or re.fullmatch(r'[-=*#\s]*', t):
            continue
        if t.lower() in ('error:', 'error'):
            head = t + ' '
            continue
        return (head + t)[:300]
    return (head or '(no output)').strip()


def names_with_line(stderr, name):
    """True if stderr names `name` with a line: name:N, or 'line N'/'row N' on a line naming it."""
    if re.search(re.escape(name) + r':\d+', stderr):
        return True
    for ln in stderr.splitlines():
        if name in ln and re.search(r'\b(line|row)\s+\d+', ln, re.I):
            return True
    return False


def sig_outcome(rc):
    if rc is None:
        return 'timeout'
    if rc < 0 or rc > 128:
        return 'signal'
    return None


def evaluate(case, pulvis, src, root, mem_gb):
    d, scene = materialize(case, src, root)
    sets = [s.replace(ID, case.name) for s in case.sets]
    setargs = sum((['--set', s] for s in sets), [])
    rc, out, err, secs = run_cmd([pulvis, 'check', scene] + setargs, d, CHECK_TIMEOUT, mem_gb)
    detail = f'check exit {rc if rc is not None else "timeout"} ({secs:.1f} s): ' + first_line(
        err if rc != 0 else out)
    bad = sig_outcome(rc)
    if bad:
        return bad, detail
    if rc == 0:
        end = BASES[case.base][3]
        rrc, rout, rerr, rsecs = run_cmd(
            [pulvis, 'run', scene, '--out', os.path.join(d, 'out'), '--no-vtk', '--quiet'] +
            setargs + ['--set', f'time.end={end}'], d, RUN_TIMEOUT, mem_gb)
        rdetail = f'; run exit {rrc if rrc is not None else "timeout"} ({rsecs:.1f} s): ' + \
            first_line(rerr or rout)
        bad = sig_outcome(rrc)
        if bad:
            return bad, detail + rdetail
        if case.valid:
            return ('ok' if rrc == 0 else 'run_failed'), detail + rdetail
        return 'accepted_invalid', detail + rdetail
    if case.valid:
        return 'rejected_valid', detail
    if rc == 1:
        return 'exit1', detail
    if rc != 2:
        return 'exit_other', detail
    for name, need_line in case.expect:
        alts = name if isinstance(name, list) else [name]
        alts = [(case.name + '.yaml' if a == SCENE else a.replace(ID, case.name)) for a in alts]
        hit = [a for a in alts if a in err]
        if not hit:
            return 'message_without_file', detail + f'  [expected {alts[0]!r} in the message]'
        if need_line and not any(names_with_line(err, a) for a in hit):
            return 'message_without_line', detail + f'  [expected {hit[0]}:LINE]'
    return 'ok', detail


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('pulvis')
    ap.add_argument('src')
    ap.add_argument('--list', action='store_true', help='list the cases, run nothing')
    ap.add_argument('--only', help='comma-separated classes to run')
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--keep', help='write the cases into DIR and keep them')
    ap.add_argument('--mem-limit-gb', type=float, default=6.0,
                    help='address-space limit per pulvis process (0: none); default 6')
    ap.add_argument('--verbose', action='store_true', help='print a line for every case')
    a = ap.parse_args()
    src = os.path.abspath(a.src)
    pulvis = os.path.abspath(a.pulvis)

    substrate = False
    if not a.list or os.access(pulvis, os.X_OK):
        rc, _, _, _ = run_cmd([pulvis, 'check', os.path.join(src, 'cases/plate_heatup/scene.yaml')],
                              src, 60, 0)
        substrate = rc == 0
    cases = Generator(src, substrate).generate()
    if a.only:
        only = set(a.only.split(','))
        unknown = only - set(CLASSES)
        if unknown:
            ap.error(f'unknown class {", ".join(sorted(unknown))}; classes: {", ".join(CLASSES)}')
        cases = [c for c in cases if c.cls in only]
    if a.list:
        for c in cases:
            print(f'{c.name}  {c.cls:16s} {c.desc}' + (f'  --set {c.sets}' if c.sets else ''))
        print(f'{len(cases)} cases' + ('' if substrate else ' (no substrate support: '
                                                           'substrate scenes left out)'))
        return 0

    root = os.path.abspath(a.keep) if a.keep else tempfile.mkdtemp(prefix='pulvis_fuzz_')
    os.makedirs(root, exist_ok=True)
    t0 = time.monotonic()
    print(f'pulvis fuzz suite: {len(cases)} cases, {a.jobs} jobs, substrate '
          f'{"supported" if substrate else "not supported (substrate scenes left out)"}',
          flush=True)
    results = {}
    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
            futs = {pool.submit(evaluate, c, pulvis, src, root, a.mem_limit_gb): c for c in cases}
            for fut in concurrent.futures.as_completed(futs):
                c = futs[fut]
                try:
                    results[c.id] = fut.result()
                except Exception as e:  # a bug of the suite, not of pulvis
                    results[c.id] = ('suite_error', f'{type(e).__name__}: {e}')
    finally:
        if not a.keep:
            shutil.rmtree(root, ignore_errors=True)
    fails = 0
    for c in cases:
        outcome, detail = results[c.id]
        if outcome != 'ok':
            fails += 1
        if outcome != 'ok' or a.verbose:
            sets = f' --set {" --set ".join(repr(s) for s in c.sets)}' if c.sets and \
                '--set' not in c.desc else ''
            print(f'{outcome.upper():22s} {c.name} [{c.cls}] {c.desc}{sets} :: {detail}')
    cols = [o for o in OUTCOMES + ['suite_error'] if any(r[0] == o for r in results.values())]
    cols = ['ok'] + [o for o in cols if o != 'ok']
    print()
    print(f'{"class":18s}{"cases":>7s}' + ''.join(f'{o:>{max(len(o), 4) + 2}s}' for o in cols))
    tot = {o: 0 for o in cols}
    for cl in CLASSES:
        cs = [c for c in cases if c.cls == cl]
        if not cs:
            continue
        row = f'{cl:18s}{len(cs):7d}'
        for o in cols:
            n = sum(1 for c in cs if results[c.id][0] == o)
            tot[o] += n
            row += f'{n:>{max(len(o), 4) + 2}d}'
        print(row)
    print(f'{"total":18s}{len(cases):7d}' + ''.join(f'{tot[o]:>{max(len(o), 4) + 2}d}'
                                                    for o in cols))
    print(f'\n{len(cases) - fails} of {len(cases)} cases ok, {fails} failing '
          f'({time.monotonic() - t0:.0f} s)' + (f'; cases kept in {root}' if a.keep else ''))
    return 0 if fails == 0 else 1


if __name__ == '__main__':
    sys.exit(main())
