"""Rule notations: lexer, parsers, resolution, formatters, .fis/.fll files (stdlib only).

:func:`fddcli.rules.parse.parse_rules` reads any notation into :mod:`fddcli.rules.ast`,
:func:`fddcli.rules.resolve.resolve_rules` fills names and indices against a system's variables,
:func:`fddcli.rules.format.format_rules` writes them back; see fdd-rules(7) for the grammar.
"""
