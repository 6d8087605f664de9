"""What the analysis tools under tools/ share: JSONL reading that names the
file and line of a bad record, and the error contract of the trajfuse
commands (one line naming what and where, exit 2 for bad input)."""
import json
import sys


class ToolInputError(Exception):
    pass


def read_jsonl(path):
    """Yields (line number, record) of a JSONL file; ToolInputError names path:line."""
    try:
        f = open(path)
    except OSError as e:
        raise ToolInputError("%s: cannot read: %s" % (path, e.strerror or e))
    with f:
        for n, line in enumerate(f, 1):
            if not line.strip():
                continue
            try:
                yield n, json.loads(line)
            except ValueError as e:
                raise ToolInputError("%s:%d: not JSON: %s" % (path, n, e))


def field(record, key, where):
    if not isinstance(record, dict) or key not in record:
        raise ToolInputError("%s: missing field '%s'" % (where, key))
    return record[key]


def run_tool(name, main):
    """Runs main(); bad input ends in one line on stderr and exit 2."""
    try:
        main()
    except ToolInputError as e:
        sys.stderr.write("%s: error: %s\n" % (name, e))
        sys.exit(2)
