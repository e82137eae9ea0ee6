"""Every public name has a numpydoc Examples section that runs as a doctest (issue 10).

The names are read from ``raypile.__all__`` when the tests are collected, so a name added
later is checked too. For each one: its docstring has an ``Examples`` section (the numpydoc
header, underlined to its length) with at least one ``>>>`` line, and ``pytest
--doctest-modules`` collects that docstring: the object is defined in a module under
``raypile/`` and the doctest finder of that module finds its examples under the object's
name. (The doctests themselves run with the package: ``pytest raypile``.)
"""

import doctest
import functools
import importlib
import inspect
import re
from pathlib import Path

import pytest

import raypile as rp

PACKAGE_DIR = Path(rp.__file__).resolve().parent
# a numpydoc section header: the name, then a line of dashes as long as the name
SECTION = re.compile(r"^([A-Za-z][A-Za-z ]*)\n(-+)$", re.MULTILINE)


def _owner(obj):
    """The object whose docstring ``inspect.getdoc`` reads and doctest collects: the object
    itself for a module, class or function, its class for any other instance (for example
    a mapping made at import time)."""
    if inspect.ismodule(obj) or inspect.isclass(obj) or inspect.isroutine(inspect.unwrap(obj)):
        return inspect.unwrap(obj)
    return type(obj)


def _sections(doc):
    """``{name: body}`` of the numpydoc sections of ``doc`` (headers underlined to length)."""
    heads = [m for m in SECTION.finditer(doc) if len(m.group(2)) == len(m.group(1).rstrip())]
    out = {}
    for m, nxt in zip(heads, heads[1:] + [None]):
        out[m.group(1).rstrip()] = doc[m.end() : nxt.start() if nxt else len(doc)]
    return out


@functools.cache
def _collected(module_name):
    """``{test name: number of examples}`` that pytest's doctest collection finds in a
    module (the same finder over the module's namespace)."""
    module = importlib.import_module(module_name)
    return {t.name: len(t.examples) for t in doctest.DocTestFinder().find(module)}


@pytest.mark.parametrize("name", rp.__all__)
def test_public_name_has_an_examples_section(name):
    doc = inspect.getdoc(getattr(rp, name)) or ""
    assert doc, f"rp.{name} has no docstring"
    sections = _sections(doc)
    assert "Examples" in sections, (
        f"rp.{name} has no numpydoc 'Examples' section (a line 'Examples' underlined by "
        f"'--------'); its sections are {sorted(sections)}"
    )
    assert re.search(r"^>>> ", sections["Examples"], re.MULTILINE), (
        f"the Examples section of rp.{name} has no '>>>' line"
    )


@pytest.mark.parametrize("name", rp.__all__)
def test_public_examples_are_collected_as_doctests(name):
    owner = _owner(getattr(rp, name))
    module_name = owner.__name__ if inspect.ismodule(owner) else owner.__module__
    module = importlib.import_module(module_name)
    path = Path(module.__file__).resolve()
    assert PACKAGE_DIR in path.parents, (
        f"rp.{name} is defined in {path}, outside raypile/: pytest --doctest-modules "
        "would not collect its examples"
    )
    # what DocTestFinder finds on the object itself ...
    own = doctest.DocTestFinder(recurse=False).find(owner, module=module)
    assert own and own[0].examples, f"doctest finds no examples in the docstring of rp.{name}"
    # ... and finds again when it walks the module, as pytest does
    test_name = module_name if inspect.ismodule(owner) else f"{module_name}.{owner.__qualname__}"
    found = _collected(module_name)
    assert found.get(test_name, 0) >= len(own[0].examples), (
        f"pytest --doctest-modules does not collect the examples of rp.{name} "
        f"(looked for {test_name!r} in {module_name})"
    )
