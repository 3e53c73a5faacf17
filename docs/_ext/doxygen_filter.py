"""Doxygen INPUT_FILTER for the public headers: prints the header named on the command line with
C++14 digit separators removed (``1'000'000`` -> ``1000000``). Doxygen 1.9 splits such literals
into ``1 '000 '000``, which Sphinx's C++ domain cannot parse in a default argument."""

import re
import sys

with open(sys.argv[1], encoding="utf-8") as f:
    sys.stdout.write(re.sub(r"(?<=[0-9a-fA-F])'(?=[0-9a-fA-F])", "", f.read()))
