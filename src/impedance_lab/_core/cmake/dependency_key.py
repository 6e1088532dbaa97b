"""Print a SHA-256 of the build requirements that the compiled engine is made of.

CMakeLists.txt calls this with the build environment's Python. Every installed wheel's
RECORD lists the SHA-256 of each of its files; the lines under ``cmeel.prefix/`` (pin's C++
library, Eigen, Boost, coal, urdfdom: headers, libraries, CMake files) and ``nanobind/`` are
what the engine is compiled and linked against, and they do not depend on where pip put the
environment. Prints nothing when a distribution has no RECORD (then nothing is reused).
"""

import hashlib
import importlib.metadata
import sys

PREFIXES = ("cmeel.prefix/", "nanobind/")


def main() -> None:
    lines = []
    for dist in importlib.metadata.distributions():
        record = dist.read_text("RECORD")
        files = dist.files or []
        if not any(str(f).startswith(PREFIXES) for f in files):
            continue
        if record is None:
            return
        name = dist.metadata["Name"]
        lines.append(f"{name}=={dist.version}")
        lines += sorted(
            line
            for line in record.splitlines()
            if line.startswith(PREFIXES) and "__pycache__" not in line
        )
    lines.append(sys.implementation.cache_tag or "")
    lines.sort()
    sys.stdout.write(hashlib.sha256("\n".join(lines).encode()).hexdigest())


if __name__ == "__main__":
    main()
