"""Locate keys in the text of a YAML scene and edit that text in place (standard library only).

This is not a YAML parser for arbitrary files: it understands the subset the scenes in this
repository are written in (block maps, block lists with `- ` items, flow maps and lists that may
span lines, plain and quoted scalars, `#` comments) and records, for every key and list item, the
character offsets of the key, of its value and of the whole entry. The fuzz suite uses those
offsets to mutate the text of real scenes (rename a key, replace or delete a value, insert a key)
so that the mutated file keeps the layout, comments and flow style of the original.

A path is a tuple of map keys (str) and list indices (int), e.g. ('walls', 1, 'motion', 0,
'velocity').
"""

import re

_KEY_RE = re.compile(r'("[^"\n]*"|\'[^\'\n]*\'|[A-Za-z0-9_$][^:#\n{}\[\],]*?)[ \t]*:(?=[ \t]|$)')


class Node:
    """A value: kind 'map', 'seq' or 'scalar'; style 'block' or 'flow'; start/end offsets."""

    def __init__(self, kind, style, start, end, text=None):
        self.kind, self.style, self.start, self.end, self.text = kind, style, start, end, text
        self.entries = []  # map: Entry
        self.items = []  # seq: Item

    def is_number(self):
        if self.kind != 'scalar' or self.text is None:
            return False
        try:
            float(self.text)
        except ValueError:
            return False
        return self.text.lower() not in ('nan', 'inf', '-inf', 'infinity')

    def is_bool(self):
        return self.kind == 'scalar' and self.text in ('true', 'false')

    def is_vector(self):
        return self.kind == 'seq' and len(self.items) == 3 and all(
            i.value.is_number() for i in self.items)

    def keys(self):
        return [e.key for e in self.entries]


class Entry:
    """A map entry: key text and offsets, its value, and the span that deletes the entry."""

    def __init__(self, key, kstart, kend, colon_end, value, estart, eend, dash_first=False):
        self.key, self.kstart, self.kend, self.colon_end = key, kstart, kend, colon_end
        self.value, self.estart, self.eend, self.dash_first = value, estart, eend, dash_first


class Item:
    def __init__(self, value, istart, iend):
        self.value, self.istart, self.iend = value, istart, iend


class ParseError(Exception):
    pass


def _strip_comment(s):
    """The part of a line before a comment (a '#' at the start or after white space, unquoted)."""
    q = None
    for i, ch in enumerate(s):
        if q:
            if ch == q:
                q = None
        elif ch in '"\'' and (i == 0 or s[i - 1] in ' \t:{[,-'):
            q = ch
        elif ch == '#' and (i == 0 or s[i - 1] in ' \t'):
            return s[:i]
    return s


class _Parser:
    def __init__(self, text):
        self.t = text
        self.lines = []
        pos = 0
        for ln in text.split('\n'):
            self.lines.append((pos, pos + len(ln)))
            pos += len(ln) + 1

    def line(self, i):
        s, e = self.lines[i]
        return self.t[s:e]

    def sig(self, i):
        return _strip_comment(self.line(i)).strip() != ''

    def indent(self, i):
        ln = self.line(i)
        return len(ln) - len(ln.lstrip(' '))

    def next_sig(self, i):
        while i < len(self.lines) and not self.sig(i):
            i += 1
        return i

    def line_of(self, off):
        for i, (s, e) in enumerate(self.lines):
            if s <= off <= e:
                return i
        return len(self.lines) - 1

    def eol(self, i):
        """Offset just past line i's newline (or the end of the text)."""
        return min(self.lines[i][1] + 1, len(self.t))

    # ---- block structure ----
    def parse_block(self, i, col):
        ln = self.line(i)
        rest = ln[col:]
        if rest.startswith('- ') or rest.rstrip() == '-':
            return self.parse_seq(i, col)
        if _KEY_RE.match(ln, col):
            return self.parse_map(i, col)
        raise ParseError(f'line {i + 1}: unsupported block content')

    def parse_map(self, i, col):
        node = Node('map', 'block', self.lines[i][0] + col, None)
        first, last = True, i
        while i < len(self.lines):
            if not self.sig(i):
                i += 1
                continue
            if not first and self.indent(i) != col:
                break
            ln = self.line(i)
            ls = self.lines[i][0]
            m = _KEY_RE.match(ln, col)
            if not m:
                break
            key = m.group(1).strip('"\'')
            kstart, kend, colon_end = ls + m.start(1), ls + m.end(1), ls + m.end()
            dash_first = first and col != self.indent(i)
            estart = kstart if dash_first else ls
            rest = _strip_comment(ln[m.end():])
            if rest.strip() == '':
                j = self.next_sig(i + 1)
                if j < len(self.lines) and (self.indent(j) > col or (
                        self.indent(j) == col and self.line(j)[col:].startswith('- ')
                        and not dash_first)):
                    value, nxt, last = self.parse_block(j, self.indent(j))
                    eend = self.eol(last)
                    i = nxt
                else:
                    value = Node('scalar', 'block', colon_end, colon_end, '')
                    eend, last, i = self.eol(i), i, i + 1
            else:
                vstart = colon_end + (len(rest) - len(rest.lstrip()))
                if rest.lstrip()[0] in '{[':
                    value, end = self.parse_flow(vstart)
                    last = self.line_of(end)
                    eend, i = self.eol(last), last + 1
                else:
                    value = self.scalar_at(vstart, ls + m.end() + len(rest.rstrip()))
                    eend, last, i = self.eol(i), i, i + 1
            node.entries.append(Entry(key, kstart, kend, colon_end, value, estart, eend, dash_first))
            first = False
        node.end = self.lines[last][1]
        return node, i, last

    def parse_seq(self, i, col):
        node = Node('seq', 'block', self.lines[i][0] + col, None)
        last = i
        while i < len(self.lines):
            if not self.sig(i):
                i += 1
                continue
            ln = self.line(i)
            if self.indent(i) != col or not (ln[col:].startswith('- ') or ln[col:].rstrip() == '-'):
                break
            ls = self.lines[i][0]
            c = col + 1
            while c < len(ln) and ln[c] == ' ':
                c += 1
            rest = _strip_comment(ln[c:])
            if rest.strip() == '':
                j = self.next_sig(i + 1)
                value, i, last = self.parse_block(j, self.indent(j))
            elif rest[0] in '{[':
                value, end = self.parse_flow(ls + c)
                last = self.line_of(end)
                i = last + 1
            elif _KEY_RE.match(ln, c):
                value, i, last = self.parse_map(i, c)
            else:
                value = self.scalar_at(ls + c, ls + c + len(rest.rstrip()))
                last, i = i, i + 1
            node.items.append(Item(value, ls, self.eol(last)))
        node.end = self.lines[last][1]
        return node, i, last

    def scalar_at(self, start, end):
        text = self.t[start:end].strip()
        if len(text) >= 2 and text[0] == text[-1] and text[0] in '"\'':
            text = text[1:-1]
        return Node('scalar', 'block', start, end, text)

    # ---- flow collections ----
    def skip_ws(self, p):
        t = self.t
        while p < len(t):
            if t[p] in ' \t\r\n':
                p += 1
            elif t[p] == '#' and (p == 0 or t[p - 1] in ' \t\n'):
                while p < len(t) and t[p] != '\n':
                    p += 1
            else:
                break
        return p

    def parse_flow(self, p):
        """Parses the flow node at offset p; returns (node, end offset)."""
        t = self.t
        p = self.skip_ws(p)
        if t[p] == '{':
            node = Node('map', 'flow', p, None)
            p = self.skip_ws(p + 1)
            while t[p] != '}':
                ks = p
                while t[p] not in ':,}\n':
                    p += 1
                key = t[ks:p].strip().strip('"\'')
                ke = ks + len(t[ks:p].rstrip())
                if t[p] != ':':
                    raise ParseError(f'offset {p}: expected ":" in a flow map')
                colon_end = p + 1
                value, p = self.parse_flow(p + 1)
                node.entries.append(Entry(key, ks, ke, colon_end, value, ks, value.end))
                p = self.skip_ws(p)
                if t[p] == ',':
                    p = self.skip_ws(p + 1)
            node.end = p + 1
            return node, p + 1
        if t[p] == '[':
            node = Node('seq', 'flow', p, None)
            p = self.skip_ws(p + 1)
            while t[p] != ']':
                value, p = self.parse_flow(p)
                node.items.append(Item(value, value.start, value.end))
                p = self.skip_ws(p)
                if t[p] == ',':
                    p = self.skip_ws(p + 1)
            node.end = p + 1
            return node, p + 1
        if t[p] in '"\'':
            q = t.index(t[p], p + 1)
            return Node('scalar', 'flow', p, q + 1, t[p + 1:q]), q + 1
        s = p
        while p < len(t) and t[p] not in ',]}\n' and not (t[p] == '#' and t[p - 1] in ' \t'):
            p += 1
        e = s + len(t[s:p].rstrip())
        return Node('scalar', 'flow', s, e, t[s:e]), e


def parse(text):
    """The root map of a scene's text."""
    p = _Parser(text)
    i = p.next_sig(0)
    root, _, _ = p.parse_map(i, 0)
    return root


# ---- lookup ----

def lookup(root, path):
    """(parent node, Entry or Item, value node) of a path; KeyError if absent."""
    node, holder, parent = root, None, None
    for comp in path:
        parent = node
        if isinstance(comp, int):
            if node.kind != 'seq' or comp >= len(node.items):
                raise KeyError(path)
            holder = node.items[comp]
        else:
            if node.kind != 'map':
                raise KeyError(path)
            found = [e for e in node.entries if e.key == comp]
            if not found:
                raise KeyError(path)
            holder = found[0]
        node = holder.value
    return parent, holder, node


def has(text, path):
    try:
        lookup(parse(text), path)
        return True
    except KeyError:
        return False


def walk(node, path=()):
    """Yields (path, Entry, value) for every map entry below node, depth first, in file order."""
    if node.kind == 'map':
        for e in node.entries:
            yield path + (e.key,), e, e.value
            yield from walk(e.value, path + (e.key,))
    elif node.kind == 'seq':
        for k, it in enumerate(node.items):
            yield from walk(it.value, path + (k,))


def line_of(text, path):
    """1-based line of a path's key (or list item)."""
    _, holder, _ = lookup(parse(text), path)
    off = holder.kstart if isinstance(holder, Entry) else holder.value.start
    return text.count('\n', 0, off) + 1


# ---- edits ----

def _splice(text, start, end, new):
    return text[:start] + new + text[end:]


def set_value(text, path, new):
    """Replaces the value at path by the inline YAML `new` (one line)."""
    _, holder, value = lookup(parse(text), path)
    if value.style == 'block' and value.kind in ('map', 'seq'):
        if isinstance(holder, Entry):
            return _splice(text, holder.colon_end, holder.eend, ' ' + new + '\n')
        return _splice(text, value.start, holder.iend, new + '\n')
    if value.kind == 'scalar' and value.start == value.end:  # an empty (null) value
        return _splice(text, value.start, value.end, ' ' + new)
    return _splice(text, value.start, value.end, new)


def rename_key(text, path, new_key):
    _, e, _ = lookup(parse(text), path)
    return _splice(text, e.kstart, e.kend, new_key)


def delete(text, path):
    """Removes the map entry (or list item) at path."""
    parent, holder, _ = lookup(parse(text), path)
    if isinstance(holder, Item):
        if parent.style == 'block':
            return _splice(text, holder.istart, holder.iend, '')
        its = parent.items
        k = its.index(holder)
        if k + 1 < len(its):
            return _splice(text, holder.istart, its[k + 1].istart, '')
        if k > 0:
            return _splice(text, its[k - 1].iend, holder.iend, '')
        return _splice(text, holder.istart, holder.iend, '')
    ents = parent.entries
    k = ents.index(holder)
    if parent.style == 'flow':
        if k + 1 < len(ents):
            return _splice(text, holder.estart, ents[k + 1].estart, '')
        if k > 0:
            return _splice(text, ents[k - 1].value.end, holder.eend, '')
        return _splice(text, holder.estart, holder.eend, '')
    if holder.dash_first:
        if k + 1 < len(ents):
            return _splice(text, holder.kstart, ents[k + 1].kstart, '')
        return _splice(text, holder.kstart, holder.eend, '{}\n')
    return _splice(text, holder.estart, holder.eend, '')


def insert(text, map_path, key, value, after=None):
    """Adds `key: value` to the map at map_path (after the entry `after`, else at its end)."""
    root = parse(text)
    node = root if not map_path else lookup(root, map_path)[2]
    if node.kind != 'map':
        raise KeyError(map_path)
    ents = node.entries
    ref = ents[-1] if after is None else [e for e in ents if e.key == after][0]
    if node.style == 'flow':
        return _splice(text, ref.value.end, ref.value.end, f', {key}: {value}')
    col = ents[0].kstart - text.rfind('\n', 0, ents[0].kstart) - 1
    return _splice(text, ref.eend, ref.eend, ' ' * col + f'{key}: {value}\n')


def append_item(text, seq_path, item):
    """Appends an inline item to the list at seq_path."""
    _, holder, node = lookup(parse(text), seq_path)
    if node.kind != 'seq':
        raise KeyError(seq_path)
    if node.style == 'flow':
        end = node.end - 1
        return _splice(text, end, end, (', ' if node.items else '') + item)
    last = node.items[-1]
    col = node.start - text.rfind('\n', 0, node.start) - 1
    return _splice(text, last.iend, last.iend, ' ' * col + '- ' + item + '\n')
