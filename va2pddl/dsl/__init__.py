"""The DSL: grammar, parser and syntax tree with source spans."""

from .parser import parse, parse_file, read_source

__all__ = ["parse", "parse_file", "read_source"]
