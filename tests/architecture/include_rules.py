#!/usr/bin/env python3
"""The architecture rules of perch (issue "Architecture: dependencies in one direction"), checked
on every #include and CMakeLists.txt of the production tree:

1. Folders depend in one order: engine/core < {controllers, engine/sampling} < engine's simulation
   < engine/study < engine < reports/forms < reports/files < {reports/gate, reports/pages} < reports
   < sweeps < {cli, python}. No include goes against it, and
   folders of one rank (the two middle ones, the gate and
   the pages, cli/ and the Python module's python/) do not include
   each other. engine/ holds two rooms for now: the simulation of one run (SIMULATION_ROOM: the
   simulator, its options and closed loop, the success criteria, the contact quantities), which
   the study holds options of and builds closed loops for, below engine/study; and the runners
   (one run, the batch, Monte Carlo, sensitivities, rare events), which run a Study, above it.
2. Only cli/ includes CLI11, writes to stdout or stderr, or knows exit codes (cli/exit_codes.h).
3. Each folder's CMake targets compile only that folder's files (no target_sources, no source
   path outside it) and link only perch targets below them. libperch.so (perch_library, defined in
   the top CMakeLists.txt from every library's objects) sits above sweeps/ and below {cli, python},
   which link it; the top CMakeLists.txt is not one of the folders checked here.
4. SUNDIALS headers only in the simulator, the fixed vector and the ODE helpers; TBB only in the
   batch runner; MPI only in the rank code; yaml-cpp only in the config reader and the study
   reader's .cc files (engine/study/: the section readers, ReadStudy, the format description and
   the derived studies);
   zstd only in reports/files/zstd_frames.cc; pybind11 and Python's C API only in python/perch_module.cc and
   the Python law adapter (python/python_law.{h,cc});
   NLopt only in the tuner (sweeps/tuner.cc); the dynamic loader (dlfcn.h) only in the plugin
   loader (controllers/plugin_loader.cc) and the ODE helpers (which SUNDIALS is loaded).
   No other header reaches one of them through its includes.
5. The closed loop (engine/closed_loop.h), the simulation options and the outcome are the
   integrator-free pieces that the study, the sensitivities and the success criteria use: none of
   them reaches the simulator (engine/simulator.h) through its includes.
6. No library header (anything outside cli/ and python/) declares a function taking
   `std::string* error`: a library reports failure as a Status (engine/core/status.h), whose kind
   says whose fault it was (issue 24 §3 converted the last of them; no header is excepted).

Usage: include_rules.py ROOT        check the tree at ROOT (exit 1 listing every violation)
       include_rules.py --self-test ROOT   also check that a planted engine -> reports include and a
                                           planted `std::string* error` declaration fail
"""
import os
import re
import shutil
import sys
import tempfile

LAYERS = [  # (folder, rank); a file belongs to the longest folder that contains it
    ("engine/core", 0),
    ("controllers", 1),
    ("engine/sampling", 1),
    ("engine/study", 3),  # the study format and its reader: above the simulation, below the runners
    ("engine", 4),
    # reports/ in rooms, lowest first: the forms of results (values in, text out), the on-disk run
    # format that writes them, then the gate and the pages beside each other; reports/ itself (the
    # study schema, and perch_reports, the one target the layers above link) above its rooms.
    ("reports/forms", 5),
    ("reports/files", 6),
    ("reports/gate", 7),
    ("reports/pages", 7),
    ("reports", 8),
    ("sweeps", 9),
    ("cli", 10),
    ("python", 10),  # the Python module's binding code: beside cli/, never included by a library
]
# The simulation of one run, a room of engine/ below engine/study (rule 1): its files by name, as
# engine/ does not yet give it a folder of its own. The closed loop and the simulation options are
# listed ahead of their own files (issue 24's carve of the simulator).
SIMULATION_ROOM = ("engine (simulation)", 2, {
    "engine/simulator.h", "engine/simulator.cc", "engine/fixed_vector.h", "engine/fixed_vector.cc",
    "engine/success.h", "engine/success.cc", "engine/contact_quantities.h", "engine/contact_quantities.cc",
    "engine/closed_loop.h", "engine/closed_loop.cc", "engine/run_memory.h", "engine/run_memory.cc",
    "engine/simulation_options.h",
    "engine/simulation_options.cc", "engine/outcome.h"})
SOURCE_ENDINGS = (".h", ".cc", ".cc.in")

# Rule 4: third-party headers and the files allowed to include them.
RESTRICTED = {
    "SUNDIALS": (re.compile(r"^(cvodes?|arkode|sundials|nvector|sunlinsol|sunmatrix|sunnonlinsol)/"),
                 {"engine/simulator.cc", "engine/fixed_vector.h", "engine/fixed_vector.cc",
                  "engine/core/ode_integration.cc"}),
    "TBB": (re.compile(r"^(tbb|oneapi)/"), {"engine/batch.cc"}),
    "MPI": (re.compile(r"^mpi\.h$"), {"engine/mpi_ranks.cc"}),
    "zstd": (re.compile(r"^zstd\.h$"), {"reports/files/zstd_frames.cc"}),
    "pybind11": (re.compile(r"^(pybind11/|Python\.h$)"), {"python/perch_module.cc", "python/python_law.h",
                                                           "python/python_law.cc"}),
    "NLopt": (re.compile(r"^nlopt\.h(pp)?$"), {"sweeps/tuner.cc"}),
    # The dynamic loader: plugins are opened in one place; the ODE helpers ask which SUNDIALS loaded.
    "dlfcn": (re.compile(r"^dlfcn\.h$"), {"controllers/plugin_loader.cc", "engine/core/ode_integration.cc"}),
    "yaml-cpp": (re.compile(r"^yaml-cpp/"),
                 {"engine/core/config_reader.cc", "engine/study/section_readers.cc", "engine/study/study_reader.cc",
                  "engine/study/study_format.cc", "engine/study/derived_study.cc", "engine/study/set_overrides.cc",
                  "engine/study/study_json.cc"}),
}

# Rule 5: headers that must never reach engine/simulator.h.
INTEGRATOR_FREE = ("engine/closed_loop.h", "engine/simulation_options.h", "engine/outcome.h")

# Rule 6: a declaration taking `std::string* error`, which no library header may hold.
STRING_ERROR = re.compile(r"std::string\s*\*\s*error\b")

PRINTING = re.compile(r"std::(cout|cerr|clog)\b|\b(std::)?(printf|fprintf|puts|fputs|perror)\s*\(|\bstd(out|err)\b")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)


def folder_of(path):
    room, rank, files = SIMULATION_ROOM
    if path in files:
        return (room, rank)
    best = None
    for folder, rank in LAYERS:
        if path == folder or path.startswith(folder + "/"):
            if best is None or len(folder) > len(best[0]):
                best = (folder, rank)
    return best


def production_files(root):
    for top in ("engine", "controllers", "sweeps", "reports", "cli", "python"):
        for dirpath, _, names in os.walk(os.path.join(root, top)):
            for name in names:
                if name.endswith(SOURCE_ENDINGS) or name == "CMakeLists.txt":
                    yield os.path.relpath(os.path.join(dirpath, name), root)


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = re.sub(r'"(\\.|[^"\\\n])*"', '""', text)  # string literals cannot print or include
    return re.sub(r"//[^\n]*", "", text)


def includes(root, path):
    with open(os.path.join(root, path), encoding="utf-8") as f:
        return [(kind, name) for kind, name in INCLUDE.findall(f.read())]


def check(root):
    errors = []
    files = sorted(production_files(root))
    sources = [f for f in files if f.endswith(SOURCE_ENDINGS)]
    cmakes = [f for f in files if f.endswith("CMakeLists.txt")]
    project = {f for f in sources}
    graph = {}
    for path in sources:
        here = folder_of(path)
        graph[path] = []
        for kind, name in includes(root, path):
            if kind == '"':
                if name not in project:
                    continue  # generated or test-only headers
                graph[path].append(name)
                there = folder_of(name)
                if there[1] > here[1] or (there[1] == here[1] and there[0] != here[0]):
                    errors.append(f"rule 1: {path} ({here[0]}) includes {name} ({there[0]}): against the layer order")
                if name == "cli/exit_codes.h" and here[0] != "cli":
                    errors.append(f"rule 2: {path} includes cli/exit_codes.h: only cli/ knows exit codes")
            else:
                if name.startswith("CLI/") and here[0] != "cli":
                    errors.append(f"rule 2: {path} includes <{name}>: only cli/ uses CLI11")
                for library, (pattern, allowed) in RESTRICTED.items():
                    if pattern.search(name) and path not in allowed:
                        errors.append(f"rule 4: {path} includes <{name}>: {library} belongs to "
                                      f"{', '.join(sorted(allowed))}")
        if here[0] != "cli":
            with open(os.path.join(root, path), encoding="utf-8") as f:
                code = strip_comments(f.read())
            for line_number, line in enumerate(code.split("\n"), 1):
                if PRINTING.search(line):
                    errors.append(f"rule 2: {path}:{line_number}: prints ({line.strip()}); only cli/ prints")
    # Rule 6: no `std::string* error` in a library header.
    for path in sources:
        if not path.endswith(".h") or folder_of(path)[0] in ("cli", "python"):
            continue
        with open(os.path.join(root, path), encoding="utf-8") as f:
            code = strip_comments(f.read())
        lines = [n for n, line in enumerate(code.split("\n"), 1) if STRING_ERROR.search(line)]
        if lines:
            errors.append(f"rule 6: {path}:{lines[0]}: a function takes std::string* error; return a Status "
                          "(engine/core/status.h) instead")
    # Rule 4, through headers: a header may not reach a restricted library by its includes.
    direct = {p: {n for k, n in includes(root, p) if k == "<"} for p in sources}
    for header in (p for p in sources if p.endswith(".h")):
        seen, stack = set(), [header]
        while stack:
            current = stack.pop()
            if current in seen:
                continue
            seen.add(current)
            stack.extend(graph.get(current, []))
        for library, (pattern, allowed) in RESTRICTED.items():
            if header in allowed:
                continue
            for reached in sorted(seen - {header}):
                if reached in allowed and reached.endswith(".h") and any(pattern.search(n) for n in direct[reached]):
                    errors.append(f"rule 4: {header} reaches {library} through {reached}")
    # Rule 5: the integrator-free pieces never reach the simulator.
    for piece in INTEGRATOR_FREE:
        seen, stack = set(), [piece]
        while stack:
            current = stack.pop()
            if current in seen:
                continue
            seen.add(current)
            stack.extend(graph.get(current, []))
        if "engine/simulator.h" in seen - {piece}:
            errors.append(f"rule 5: {piece} reaches engine/simulator.h: the closed loop and its options are integrator-free")
    # Rule 3: CMake targets.
    targets = {}
    for cmake in cmakes:
        folder = os.path.dirname(cmake)
        with open(os.path.join(root, cmake), encoding="utf-8") as f:
            text = re.sub(r"#[^\n]*", "", f.read())
        if "target_sources" in text:
            errors.append(f"rule 3: {cmake} uses target_sources")
        for kind, body in re.findall(r"\badd_(library|executable)\s*\(([^)]*)\)", text):
            words = body.split()
            name = words[0]
            targets[name] = folder_of(folder)
            for word in words[1:]:
                if word in ("STATIC", "SHARED", "OBJECT", "INTERFACE"):
                    continue
                if ".." in word or "CMAKE_SOURCE_DIR" in word or "/" in word.replace("${CMAKE_CURRENT_BINARY_DIR}/", ""):
                    errors.append(f"rule 3: {cmake}: target {name} compiles {word}, outside {folder}/")
    for cmake in cmakes:
        with open(os.path.join(root, cmake), encoding="utf-8") as f:
            text = re.sub(r"#[^\n]*", "", f.read())
        for body in re.findall(r"\btarget_link_libraries\s*\(([^)]*)\)", text):
            words = body.replace('"', " ").split()
            name = words[0]
            if name not in targets:
                continue
            for word in words[1:]:
                linked = re.sub(r"^\$<LINK_LIBRARY:\w+,([\w]+)>$", r"\1", word)
                if linked in targets and linked != name:
                    a, b = targets[name], targets[linked]
                    if b[1] > a[1] or (b[1] == a[1] and b[0] != a[0]):
                        errors.append(f"rule 3: {cmake}: {name} ({a[0]}) links {linked} ({b[0]}): not below it")
    return errors


def self_test(root):
    """A copy of the tree with one engine -> reports include planted must fail rule 1, and one with a
    `std::string* error` declaration planted in a library header must fail rule 6."""
    work = tempfile.mkdtemp(prefix="perch_include_rules.")
    try:
        for top in ("engine", "controllers", "sweeps", "reports", "cli", "python"):
            shutil.copytree(os.path.join(root, top), os.path.join(work, top))
        planted = os.path.join(work, "engine", "batch.cc")
        with open(planted, encoding="utf-8") as f:
            text = f.read()
        with open(planted, "w", encoding="utf-8") as f:
            f.write('#include "reports/files/records_csv.h"\n' + text)
        errors = check(work)
        wanted = "rule 1: engine/batch.cc (engine) includes reports/files/records_csv.h (reports/files)"
        if not any(e.startswith(wanted) for e in errors):
            print("FAIL: a planted engine -> reports include was not caught; got:", *errors, sep="\n  ")
            return False
        print("self-test: a planted engine -> reports include is caught")
        planted = os.path.join(work, "reports", "forms", "summary_report.h")
        with open(planted, encoding="utf-8") as f:
            text = f.read()
        with open(planted, "w", encoding="utf-8") as f:
            f.write(text.replace("}  // namespace perch", "bool Planted(int value, std::string* error);\n}  // namespace perch"))
        errors = check(work)
        wanted = "rule 6: reports/forms/summary_report.h:"
        if not any(e.startswith(wanted) and "std::string* error" in e for e in errors):
            print("FAIL: a planted std::string* error declaration was not caught; got:", *errors, sep="\n  ")
            return False
        print("self-test: a planted std::string* error declaration is caught")
        return True
    finally:
        shutil.rmtree(work)


def run_rules(argv, usage, check_tree, self_test_tree, kind, passed):
    """The command line of a rules script (this one, size_rules.py): ROOT, or --self-test ROOT (the
    self-test first); prints every violation, or `passed`."""
    if len(argv) == 3 and argv[1] == "--self-test":
        root = argv[2]
        if not self_test_tree(root):
            return 1
    elif len(argv) == 2:
        root = argv[1]
    else:
        print(usage)
        return 2
    errors = check_tree(root)
    for e in errors:
        print(e)
    if errors:
        print(f"{len(errors)} {kind} violation(s)")
        return 1
    print(passed)
    return 0


def main(argv):
    return run_rules(argv, __doc__, check, self_test, "architecture",
                     "architecture: every include and target follows the layer rules")


if __name__ == "__main__":
    sys.exit(main(sys.argv))
