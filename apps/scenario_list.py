"""``opspace list``: the shipped scenarios, one line each (name, the thesis
figures its description names, the description).

Read from the files' ``description`` alone, without loading Drake or
building a scenario: the list answered in 5–10 s when it validated every
scenario (the mesh canopies load their height grids); ``opspace run``
validates the one it runs."""

import argparse
import re
from importlib import resources
from pathlib import Path

import yaml

#: A shipped scenario's file name ends so (``diagrams.scenario``'s too).
SUFFIX = ".scenario.yaml"


class _TagsIgnored(yaml.SafeLoader):
    """YAML with the scenarios' tags (``!Quintic {...}``) read as plain
    values: only ``description`` is wanted."""


def _untagged(loader, suffix, node):
    del suffix
    if isinstance(node, yaml.MappingNode):
        return loader.construct_mapping(node)
    if isinstance(node, yaml.SequenceNode):
        return loader.construct_sequence(node)
    return loader.construct_scalar(node)


_TagsIgnored.add_multi_constructor("!", _untagged)


def shipped() -> dict[str, Path]:
    """name → file of every shipped scenario, sorted by name."""
    folder = Path(str(resources.files("opspace.apps") / "scenarios"))
    files = sorted(folder.glob("*" + SUFFIX))
    return {p.name[: -len(SUFFIX)]: p for p in files}


def description(path: Path) -> str:
    """A scenario file's ``description`` ("" without one)."""
    data = yaml.load(path.read_text(encoding="utf-8"), Loader=_TagsIgnored)
    text = data.get("description", "") if isinstance(data, dict) else ""
    return str(text)


def thesis_figure(text: str) -> str:
    """The thesis figure(s) a description names ("Fig. 8.7",
    "Figs. 7.5-7.6"), or "-"."""
    found = re.search(r"Figs?\. [0-9][0-9.,\- ]*[0-9]", text)
    return found.group(0).rstrip(", ") if found else "-"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    del parser


def main(args: argparse.Namespace) -> int:
    del args
    names = shipped()
    width = max(len(n) for n in names)
    print(f"{'scenario':<{width}}  {'thesis':<15} what it does")
    for name, path in names.items():
        text = description(path)
        print(f"{name:<{width}}  {thesis_figure(text):<15} {text}")
    return 0
