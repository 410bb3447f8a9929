"""Options shared by the commands that read or write rows (the data layer's edge)."""
from __future__ import annotations

import typer


def comma_list(values: str | list[str] | None) -> list[str] | None:
    """The words of a comma-separated option value, or of repeated ones (a list), stripped, empty ones
    dropped; None when the option is not given."""
    if values is None:
        return None
    return [w.strip() for v in ([values] if isinstance(values, str) else values) for w in v.split(",") if w.strip()]

FORMAT_OPTION = typer.Option(
    None, "--format", metavar="FMT",
    help="Output format: 'csv', 'tsv', 'csv.gz', 'tsv.gz', 'parquet' or 'arrow' (default: from the -o "
         "file's extension, CSV on stdout). Input formats are read from the extension or sniffed.")
CHUNK_OPTION = typer.Option(65536, "--chunk-rows", min=1, metavar="N",
                            help="Rows read, processed and written at a time (bounds the memory).")
FOLLOW_OPTION = typer.Option(
    False, "--follow",
    help="Live input: process and write each row as soon as it arrives (e.g. 'tail -f plant.csv | fdd … - "
         "--follow'); Ctrl-C ends it (exit 130).")
