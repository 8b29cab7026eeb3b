"""Every public member of the package has a docstring, and every one that
takes or returns a number (a ``float`` in its signature) names a unit in
brackets ("[kg]", "[rpm]", "[-]")."""
import dataclasses
import inspect
import re
import typing
import unittest

from helpers import ds

import dieselsim.sweep as sweep

UNIT = re.compile(r"\[[^\]]+\]")


def public_members():
    """(qualified name, object, owner class or None) of every public member:
    the names of dieselsim.__all__ and dieselsim.sweep.__all__, and the
    public methods and properties of their classes."""
    seen = []
    for mod, names in ((ds, ds.__all__), (sweep, sweep.__all__)):
        for name in names:
            obj = getattr(mod, name)
            seen.append(("%s.%s" % (mod.__name__, name), obj, None))
            if inspect.isclass(obj) and obj.__module__.startswith("dieselsim"):
                for attr, member in vars(obj).items():
                    if attr.startswith("_") and attr != "__init__":
                        continue
                    if attr == "__init__" and (not inspect.isfunction(member)
                                               or dataclasses.is_dataclass(obj)):
                        continue  # inherited, or generated from the documented fields
                    if isinstance(member, (staticmethod, classmethod)):
                        member = member.__func__
                    if inspect.isfunction(member) or isinstance(member, property):
                        seen.append(("%s.%s.%s" % (mod.__name__, name, attr), member, obj))
    return seen


def mentions_float(obj):
    fn = obj.fget if isinstance(obj, property) else obj
    if not inspect.isfunction(fn):
        return False
    try:
        hints = typing.get_type_hints(fn)
    except Exception:  # a hint only a type checker can evaluate
        hints = {k: v for k, v in fn.__annotations__.items()}
    return any("float" in str(h) for h in hints.values())


class TestDocstrings(unittest.TestCase):
    def test_every_public_member_has_a_docstring(self):
        members = public_members()
        self.assertGreater(len(members), 150)
        missing = []
        for qual, obj, _owner in members:
            if isinstance(obj, int) and not isinstance(obj, bool):
                continue  # constants
            if isinstance(obj, dict):
                continue
            doc = obj.__doc__ if not isinstance(obj, property) else obj.fget.__doc__
            if not doc or not doc.strip():
                missing.append(qual)
        self.assertEqual(missing, [], "members without a docstring")

    def test_numbers_have_units(self):
        no_unit = []
        n = 0
        for qual, obj, _owner in public_members():
            if not mentions_float(obj):
                continue
            n += 1
            fn = obj.fget if isinstance(obj, property) else obj
            doc = fn.__doc__ or ""
            if not UNIT.search(doc):
                no_unit.append(qual)
        self.assertGreater(n, 60)
        self.assertEqual(no_unit, [], "docstrings of numeric members without a [unit]")

    def test_the_enums_give_their_units(self):
        for enum in (ds.EngineValue, ds.EngineCycle, ds.CylinderValue, ds.TurboValue,
                     ds.ManifoldValue, ds.WastegateValue, ds.CycleQuantity):
            self.assertTrue(UNIT.search(enum.__doc__ or ""), enum.__name__)


if __name__ == "__main__":
    unittest.main()
