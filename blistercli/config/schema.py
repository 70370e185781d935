"""Config validation: every problem becomes one line naming the field and the fix.

A small declarative schema (key -> :class:`Field`) rather than a validation
library, so that messages say exactly which key, what range and what to do,
and unknown keys are answered with the nearest valid name.
"""
import copy
import difflib
import math
import re
from dataclasses import dataclass
from pathlib import Path

import yaml

from blistercli.errors import InputError


@dataclass(frozen=True)
class Field:
    kind: type                  # float, int, str, bool, list, dict
    default: object = None      # None: required unless optional
    low: float = None
    high: float = None
    choices: tuple = None
    items: object = None        # Field for list items, or a schema dict for dict items
    optional: bool = False
    unit: str = ""
    help: str = ""

    def describe_range(self):
        if self.choices:
            return "one of " + ", ".join(map(str, self.choices))
        unit = f" {self.unit}" if self.unit and self.unit != "1" else ""
        show = (lambda x: str(x)) if self.kind is int else (lambda x: f"{x:g}")
        if self.low is not None and self.high is not None:
            return f"a number in [{show(self.low)}, {show(self.high)}]{unit}"
        if self.low is not None:
            return f"a number >= {show(self.low)}{unit}"
        return f"a {self.kind.__name__}"


# libyaml's parser where PyYAML was built with it (several times faster on a long
# observations file); the same safe constructors either way
class _UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """SafeLoader that refuses a mapping with a repeated key (PyYAML keeps the last)."""


def _no_repeated_keys(loader, node, deep=False):
    seen = {}
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge":
            continue
        key = loader.construct_object(key_node, deep=True)
        line = key_node.start_mark.line + 1
        try:
            repeated = key in seen
        except TypeError:                       # an unhashable key: the loader says so
            continue
        if repeated:
            raise InputError("config", f"key {key!r} appears twice (lines {seen[key]} and {line})",
                             "keep one of them")
        seen[key] = line
    return loader.construct_mapping(node, deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _no_repeated_keys)


def parse_yaml(text, field="config"):
    """A YAML document's data; syntax errors and repeated keys as one-line InputErrors."""
    try:
        return yaml.load(text, Loader=_UniqueKeyLoader)
    except InputError as exc:
        raise InputError(field, exc.problem, exc.fix) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise InputError(field, f"YAML syntax error{where}: {problem}", "fix the YAML syntax") from None


def load_yaml(path, field="config"):
    """Read a YAML mapping from ``path``."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except IsADirectoryError:
        raise InputError(field, f"{path} is a directory", "give the path of a YAML file") from None
    except OSError as exc:
        raise InputError(field, f"cannot read {path}: {exc.strerror}", "check the path") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(field, f"{path} is not UTF-8 text (byte {exc.start})",
                         "save the config as UTF-8") from None
    data = parse_yaml(text, field)
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise InputError(field, f"top level must be a mapping of keys, got {type(data).__name__}",
                         "write 'key: value' lines")
    return data


def _number(value, f, name):
    # PyYAML (YAML 1.1) reads 1e-3 and 1.0e6 as text; accept what float() reads.
    if isinstance(value, str):
        try:
            value = float(value)
        except ValueError:
            pass
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(name, f"must be {f.describe_range()}, got {value!r}", "give a number")
    value = float(value)
    if not math.isfinite(value) and not (f.high == math.inf and value == math.inf):
        raise InputError(name, f"must be finite, got {value}", f"give {f.describe_range()}")
    if (f.low is not None and value < f.low) or (f.high is not None and value > f.high):
        raise InputError(name, f"{value:g} is out of range", f"give {f.describe_range()}")
    return value


def check_value(value, f, name, moved=None):
    if f.kind is float:
        return _number(value, f, name)
    if f.kind is int:
        if isinstance(value, bool) or not (isinstance(value, int) or
                                           (isinstance(value, float) and value.is_integer())):
            raise InputError(name, f"must be a whole number, got {value!r}",
                             f"give {f.describe_range().replace('a number', 'an integer')}")
        v = int(value)
        # compared as integers: through a float, 2**63 - 1 rounds up past its own limit
        if (f.low is not None and v < f.low) or (f.high is not None and v > f.high):
            raise InputError(name, f"{v} is out of range",
                             f"give {f.describe_range().replace('a number', 'an integer')}")
        return v
    if f.kind is bool:
        if not isinstance(value, bool):
            raise InputError(name, f"must be true or false, got {value!r}", "write true or false")
        return value
    if f.kind is str:
        if not isinstance(value, str):
            raise InputError(name, f"must be text, got {value!r}", f"give {f.describe_range()}")
        if f.choices and value not in f.choices:
            near = difflib.get_close_matches(value, f.choices, n=1)
            hint = f"did you mean {near[0]!r}?" if near else f"give {f.describe_range()}"
            raise InputError(name, f"unknown value {value!r}", hint)
        return value
    if f.kind is list:
        if isinstance(value, (int, float)) and not isinstance(value, bool) and isinstance(f.items, Field):
            value = [value]
        if not isinstance(value, list):
            raise InputError(name, f"must be a list, got {value!r}", "write [a, b, c]")
        return [check_item(v, f.items, f"{name}[{i}]", moved) for i, v in enumerate(value)]
    if f.kind is dict:
        return validate(value, f.items, name, moved)
    raise TypeError(f.kind)


def check_item(value, items, name, moved=None):
    if isinstance(items, Field):
        return check_value(value, items, name, moved)
    return validate(value, items, name, moved)


def validate(data, schema, where="", moved=None):
    """Check ``data`` against ``schema``; return a new dict with defaults filled in.

    Defaults are deep copies, so two resolved configs never share a list or a
    dict. ``moved`` maps dotted keys of an older layout ("gel.gel_volume_per_site_m3";
    "cases[].R0_m" for any list index) to where they are now, for the error message.
    """
    prefix = f"{where}." if where else ""
    if not isinstance(data, dict):
        raise InputError(where or "config", f"must be a mapping, got {data!r}",
                         "write 'key: value' entries")
    for key in data:
        if key not in schema:
            full = f"{prefix}{key}"
            index = re.search(r"\[(\d+)\]", full)
            generic = re.sub(r"\[\d+\]", "[]", full)
            if moved and generic in moved:
                now = moved[generic].replace("[]", f"[{index.group(1)}]" if index else "[]")
                raise InputError(full, "is no longer a key here", f"write it as {now}")
            near = difflib.get_close_matches(str(key), list(schema), n=1, cutoff=0.5)
            hint = f"did you mean {near[0]!r}?" if near else f"valid keys: {', '.join(schema)}"
            raise InputError(f"{prefix}{key}", "unknown key", hint)
    out = {}
    for key, f in schema.items():
        name = f"{prefix}{key}"
        if key in data and data[key] is not None:
            out[key] = check_value(data[key], f, name, moved)
        elif f.kind is dict:
            out[key] = validate({}, f.items, name)
        elif f.default is not None:
            out[key] = copy.deepcopy(f.default)
        elif f.optional:
            out[key] = None
        else:
            raise InputError(name, "is required", f"add '{key}:' ({f.describe_range()})")
    return out


def defaults(schema):
    """Every key of ``schema`` at its default (dict sections filled in too)."""
    return validate({}, schema)
