"""The DSL: grammar and parser (parser.py, with lark) and the syntax tree with source spans
(syntax.py). Nothing is imported here, so that the syntax tree comes without lark."""
