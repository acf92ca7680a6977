"""Corrupted Gmsh files must be refused cleanly: exit code 1, a message that
names the file (and the line where the damage is), no signal, no hang, bounded
memory, no half-written output. A fixed seed makes the corpus reproducible.

The corruptions of the two test meshes (ASCII msh 2.2 and 4.1 in tests/app/meshes):
truncation, byte noise, a digit turned into a letter, a duplicated block of
lines, absurd and negative counts, NaN/inf coordinates, an element referring to
a missing node, missing $End markers, an empty file, a binary file, and damage
to the v4 entity blocks (block counts, parametric flag, element type, entity
dimension). A few variants are harmless (they leave the numbers and the
structure intact) and may be accepted; the script says which and why.

  check_corrupt_msh.py --clbc build/clbc --work DIR [--list] [--keep]
"""
import argparse
import concurrent.futures
import glob
import json
import os
import random
import re
import resource
import shutil
import signal
import subprocess
import sys
import threading
import time

SEED = 20240613
TIMEOUT = 60          # s per case
MAX_RSS_MB = 1024     # peak resident memory allowed per run
AS_LIMIT = 8 << 30    # address-space cap: a runaway allocation fails instead of eating the machine


def load(source, name):
    with open(os.path.join(source, "tests", "app", "meshes", name), "rb") as f:
        return f.read()


def lines_of(data):
    return data.decode().split("\n")


def join(lines):
    return "\n".join(lines).encode()


def section_range(lines, name):
    """Indices of the first line after $name and of $Endname."""
    b = lines.index("$" + name)
    return b + 1, lines.index("$End" + name)


def replace_token(line, index, value):
    t = line.split()
    t[index] = value
    return " ".join(t)


class Corpus:
    def __init__(self, source):
        self.cases = []  # (name, bytes, harmless reason or None, extra expected fragments)
        self.rng = random.Random(SEED)
        self.v2 = load(source, "block_physical.msh")
        self.v4 = load(source, "block_physical_v4.msh")
        for tag, data in (("v2", self.v2), ("v4", self.v4)):
            self.generic(tag, data)
        self.v2_specific()
        self.v4_specific()
        self.harmless()

    def add(self, name, data, harmless=None, expect=("line ",)):
        self.cases.append((name, data, harmless, list(expect)))

    def data_lines(self, lines):
        """Line indices inside $Nodes and $Elements (where most of a file is)."""
        n0, n1 = section_range(lines, "Nodes")
        e0, e1 = section_range(lines, "Elements")
        return list(range(n0, n1)) + list(range(e0, e1))

    def generic(self, tag, data):
        rng = self.rng
        lines = lines_of(data)
        end = data.rindex(b"$EndElements")
        if tag == "v2":
            self.add(f"{tag}_empty_file", b"", expect=["empty"])
        # truncation anywhere before the final marker
        for i in range(2):
            self.add(f"{tag}_truncated_{i}", data[:rng.randrange(1, end)])
        # byte noise: bytes that are neither digits, signs, points nor white space
        for i in range(2):
            b = bytearray(data)
            for _ in range(rng.randint(1, 4)):
                b[rng.randrange(0, end)] = rng.choice(b"@#%&?!~^\x00\x7f\xff")
            self.add(f"{tag}_byte_noise_{i}", bytes(b))
        # a digit turned into a letter (never e or E, which could make a valid exponent)
        digits = [i for i, c in enumerate(data) if chr(c).isdigit()]
        for i in range(2):
            b = bytearray(data)
            b[rng.choice(digits)] = ord(rng.choice("abcdfghijklmnopqrstuvwxyzABCDFGHIJKLMNOPQRSTUVWXYZ"))
            self.add(f"{tag}_digit_to_letter_{i}", bytes(b))
        # a duplicated block of lines
        for i in range(2):
            s = rng.randrange(1, len(lines) - 2)
            n = rng.randint(1, 20)
            self.add(f"{tag}_duplicated_lines_{i}", join(lines[:s + n] + lines[s:s + n] + lines[s + n:]))
        # a non-number, a non-finite or an out-of-range coordinate
        n0, _ = section_range(lines, "Nodes")
        coord_line = n0 + 1 if tag == "v2" else lines.index("1", n0) + 1  # the first node's coordinates
        coord_index = 2 if tag == "v2" else 1
        for bad in ("nan", "1e400", "12a") if tag == "v2" else ("nan", "-inf"):
            ln = list(lines)
            ln[coord_line] = replace_token(ln[coord_line], coord_index, bad)
            self.add(f"{tag}_coordinate_{bad.replace('-', 'minus_')}", join(ln))
        # missing end markers and a missing section
        for sec in ("MeshFormat", "Nodes", "Elements") if tag == "v2" else ("Nodes", "Elements"):
            self.add(f"{tag}_missing_End{sec}", join([l for l in lines if l != "$End" + sec]))
        if tag == "v2":
            ln = list(lines)
            e0, e1 = section_range(ln, "Elements")
            self.add(f"{tag}_no_elements_section", join(ln[:e0 - 1] + ln[e1 + 1:]))

    def v2_specific(self):
        lines = lines_of(self.v2)
        n0, n1 = section_range(lines, "Nodes")
        e0, e1 = section_range(lines, "Elements")
        tet = next(i for i in range(e0 + 1, e1) if lines[i].split()[1] == "4")
        tri = e0 + 1
        for name, idx, value in (("absurd_node_count", n0, "2000000000"),
                                 ("huge_node_count", n0, "99999999999999999999"),
                                 ("negative_node_count", n0, "-139"),
                                 ("node_count_too_small", n0, "138"),
                                 ("absurd_element_count", e0, "1500000000"),
                                 ("element_count_too_large", e0, "634")):
            ln = list(lines)
            ln[idx] = value
            self.add(f"v2_{name}", join(ln))
        for name, line, index, value in (("tet_missing_node", tet, -1, "99999"),
                                         ("tet_repeated_node", tet, -1, lines[tet].split()[-2]),
                                         ("second_order_tet", tet, 1, "11"),
                                         ("unknown_element_type", tet, 1, "99"),
                                         ("wrong_tag_count", tet, 2, "3"),
                                         ("negative_physical_tag", tet, 3, "-7")):
            ln = list(lines)
            ln[line] = replace_token(ln[line], index, value)
            self.add(f"v2_{name}", join(ln))
        ln = list(lines)
        ln[n0 + 2] = replace_token(ln[n0 + 2], 0, "1")  # node 2 becomes a second node 1
        self.add("v2_duplicate_node_tag", join(ln))
        # a tet listed twice: the count is right, the topology is not
        ln = lines[:e1] + [replace_token(lines[tet], 0, "634")] + lines[e1:]
        ln[e0] = "634"
        self.add("v2_duplicate_tet", join(ln))
        # a triangle on an interior face, and one that is no face at all
        faces = {}
        for i in range(e0 + 1, e1):
            t = lines[i].split()
            if t[1] == "4":
                v = sorted(map(int, t[-4:]))
                for k in range(4):
                    f = tuple(v[:k] + v[k + 1:])
                    faces[f] = faces.get(f, 0) + 1
        inner = next(f for f, c in sorted(faces.items()) if c == 2)
        ln = lines[:e1] + [f"634 2 2 13 1 {inner[0]} {inner[1]} {inner[2]}"] + lines[e1:]
        ln[e0] = "634"
        self.add("v2_triangle_on_interior_face", join(ln))
        t = lines[tri].split()
        other = next(n for n in range(1, 140)
                     if tuple(sorted([int(t[-3]), int(t[-2]), n])) not in faces and str(n) not in t[-3:])
        ln = list(lines)
        ln[tri] = replace_token(ln[tri], -1, str(other))
        self.add("v2_triangle_not_a_face", join(ln))
        # finite but so large that volumes and edge lengths overflow: the cell check refuses
        ln = list(lines)
        ln[n0 + 1] = replace_token(ln[n0 + 1], 1, "1e200")
        self.add("v2_coordinate_1e200", join(ln), expect=["degenerate"])
        self.add("v2_version_1_header", join(["$NOD"] + lines[n0:n1] + ["$ENDNOD"]), expect=["format"])

    def v4_specific(self):
        lines = lines_of(self.v4)
        n0, n1 = section_range(lines, "Nodes")
        e0, e1 = section_range(lines, "Elements")
        ent0, ent1 = section_range(lines, "Entities")
        nb = n0 + 1                       # first node block header: "dim tag parametric n"
        # walk the element blocks to the first block of tetrahedra
        vb = e0 + 1
        while lines[vb].split()[0] != "3":
            vb += 1 + int(lines[vb].split()[3])
        tet = vb + 1
        tri_block = e0 + 1
        edits = (("absurd_node_count", n0, 1, "2000000000"),
                 ("negative_node_blocks", n0, 0, "-27"),
                 ("node_blocks_too_many", n0, 0, "28"),
                 ("max_node_tag_too_small", n0, 3, "50"),
                 ("absurd_nodes_in_block", nb, 3, "1000000000"),
                 ("nodes_in_block_plus_one", nb, 3, "2"),
                 ("parametric_flag_set", nb, 2, "1"),
                 ("node_block_dim_out_of_range", nb, 0, "9"),
                 ("absurd_element_count", e0, 1, "1500000000"),
                 ("absurd_elements_in_block", vb, 3, "1000000000"),
                 ("element_block_dim_out_of_range", vb, 0, "7"),
                 ("element_block_unknown_entity", vb, 1, "42"),
                 ("element_type_hex_with_4_nodes", vb, 2, "5"),
                 ("triangle_block_as_tets", tri_block, 2, "4"),
                 ("tet_missing_node", tet, -1, "140"),
                 ("absurd_entity_count", ent0, 0, "4000000000"),
                 ("negative_entity_count", ent0, 2, "-6"),
                 ("negative_physical_tag", ent1 - 1, 8, "-7"))
        for name, line, index, value in edits:
            ln = list(lines)
            ln[line] = replace_token(ln[line], index, value)
            self.add(f"v4_{name}", join(ln))
        # an entity in two physical groups, written consistently: deal.II's reader takes one
        ln = list(lines)
        t = ln[ent1 - 1].split()
        ln[ent1 - 1] = " ".join(t[:7] + ["2", t[8], "8"] + t[9:])
        self.add("v4_entity_in_two_physical_groups", join(ln), expect=["line ", "physical groups"])
        self.add("v4_missing_EndEntities", join([l for l in lines if l != "$EndEntities"]))
        self.add("v4_version_3", join([lines[0], "3.0 0 8"] + lines[2:]), expect=["version 3.0"])
        self.add("v4_unknown_section_before_nodes", join(lines[:3] + ["$Comments", "hello", "$EndComments"] + lines[3:]),
                 expect=["$Comments"])
        self.add("v4_binary", b"$MeshFormat\n4.1 1 8\n\x01\x00\x00\x00\n$EndMeshFormat\n"
                 + bytes(self.rng.randrange(256) for _ in range(4000)), expect=["binary"])
        self.add("v4_not_a_mesh", b"\x89PNG\r\n\x1a\n" + bytes(self.rng.randrange(256) for _ in range(2000)),
                 expect=[])

    def harmless(self):
        v2, v4 = lines_of(self.v2), lines_of(self.v4)
        self.add("v4_trailing_blank_lines", join(v4 + ["", "", ""]),
                 "blank lines after $EndElements carry nothing; Gmsh and deal.II skip white space")
        self.add("v2_crlf_line_ends", join(v2).replace(b"\n", b"\r\n"),
                 "Windows line ends: the same tokens, which Gmsh and deal.II read alike")
        self.add("v4_tabs_and_spaces", join([l.replace(" ", " \t ") for l in v4]),
                 "extra white space between tokens: the same numbers")
        self.add("v2_trailing_comment_section", join(v2[:-1] + ["$Comments", "made by hand", "$EndComments", ""]),
                 "a complete unknown section after $EndElements, which Gmsh's format allows and deal.II never reads")
        n0, _ = section_range(v4, "Nodes")
        ln = list(v4)
        ln[n0] = replace_token(ln[n0], 3, "200")
        self.add("v4_max_node_tag_too_large", join(ln),
                 "maxNodeTag is only a bound on the tags; every tag is still within it")
        # a digit of a coordinate changed into another digit: a different but well-formed mesh,
        # which the cell check may accept or refuse (inverted or degenerate cells)
        n0, n1 = section_range(v2, "Nodes")
        ln = list(v2)
        i = self.rng.randrange(n0 + 1, n1)
        ln[i] = replace_token(ln[i], 1, "0.4" if ln[i].split()[1] != "0.4" else "0.6")
        self.add("v2_moved_node", join(ln),
                 "a moved node leaves a well-formed file; the cell check judges the geometry")
        n0, n1 = section_range(v2, "Nodes")
        ln = v2[:n1] + ["140 5 5 5"] + v2[n1:]
        ln[n0] = "140"
        self.add("v2_unused_node", join(ln),
                 "a node that no element uses is well-formed; deal.II keeps it as an unused vertex")


def limit_resources():
    resource.setrlimit(resource.RLIMIT_AS, (AS_LIMIT, AS_LIMIT))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def run_case(clbc, work, case):
    name, data, harmless, expect = case
    d = os.path.join(work, name)
    os.makedirs(d)
    msh = f"{name}.msh"
    with open(os.path.join(d, msh), "wb") as f:
        f.write(data)
    cmd = [clbc, "--set", f"Mesh/Input file={msh}", "--set", "Problem/Type=calibration check",
           "--set", "Mesh/Boundary ids=bounding box", "--set", "Output/Directory=out",
           "--set", "Output/Write VTU=false", "--set", "Output/Verbosity=0"]
    t0 = time.time()
    # a singleton MPI process without Open MPI's helper daemon (orted) starts
    # faster; it changes nothing of what clbc reads or reports. The cases run
    # side by side, so each gets its own TMPDIR for Open MPI's session
    # directory: shared, one run's clean-up can remove it while another's
    # MPI_Init creates its tree ("orte_init failed", open-mpi/ompi#8510).
    tmp = os.path.join(work, "tmp", name)
    os.makedirs(tmp)
    env = dict(os.environ, OMPI_MCA_ess_singleton_isolated="1", TMPDIR=tmp)
    p = subprocess.Popen(cmd, cwd=d, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         preexec_fn=limit_resources, env=env)
    timed_out = threading.Event()

    def kill():
        timed_out.set()
        p.kill()
    timer = threading.Timer(TIMEOUT, kill)
    timer.start()
    streams = {}
    readers = [threading.Thread(target=lambda k=k, s=s: streams.__setitem__(k, s.read()))
               for k, s in (("out", p.stdout), ("err", p.stderr))]
    for r in readers:
        r.start()
    _, status, usage = os.wait4(p.pid, 0)
    timer.cancel()
    for r in readers:
        r.join()
    code = os.waitstatus_to_exitcode(status)
    p.returncode = code
    err = streams["err"].decode(errors="replace")
    res = {"name": name, "code": code, "seconds": time.time() - t0, "rss_mb": usage.ru_maxrss / 1024,
           "stderr": err.strip(), "harmless": harmless, "problems": []}
    probs = res["problems"]
    if timed_out.is_set():
        probs.append(f"no answer within {TIMEOUT} s")
    elif code < 0:
        probs.append(f"killed by signal {signal.Signals(-code).name}")
    if res["rss_mb"] > MAX_RSS_MB:
        probs.append(f"peak memory {res['rss_mb']:.0f} MB > {MAX_RSS_MB} MB")
    if code == 0 and harmless is None:
        probs.append("accepted a corrupted file")
    if code not in (0, 1) and code >= 0 and not timed_out.is_set():
        probs.append(f"exit code {code}, expected 1")
    if code == 1:
        if msh not in err:
            probs.append("the message does not name the file")
        for frag in ([] if harmless else expect):
            if frag not in err:
                probs.append(f"the message does not contain '{frag}'")
        if "Stacktrace" in err or "An error occurred in line" in err:
            probs.append("the message carries a deal.II stack banner")
    left = [f for f in glob.glob(os.path.join(d, "**", "*"), recursive=True) if ".tmp." in f or ".part." in f]
    if left:
        probs.append(f"half-written files left: {left}")
    summary = os.path.join(d, "out", "summary.json")
    if os.path.exists(summary):
        try:
            with open(summary, "rb") as f:
                status_ = json.loads(f.read().decode("utf-8")).get("status")
            if code != 0 and status_ != "failed":
                probs.append("summary.json exists and does not say failed")
        except ValueError as e:  # also UnicodeDecodeError: raw bytes of the file copied into the message
            probs.append(f"summary.json is not valid UTF-8 JSON: {e}")
    return res


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--clbc")
    p.add_argument("--mpiexec")
    p.add_argument("--source", default=os.path.join(os.path.dirname(__file__), "..", ".."))
    p.add_argument("--work")
    p.add_argument("--list", action="store_true")
    p.add_argument("--only", help="regular expression: run the matching cases only")
    p.add_argument("--jobs", type=int, default=2)
    a = p.parse_args()
    corpus = Corpus(a.source)
    cases = corpus.cases
    names = [c[0] for c in cases]
    assert len(set(names)) == len(names), "case names must be unique"
    if a.list:
        for name, data, harmless, _ in cases:
            print(f"{name:45s} {len(data):6d} bytes  {'may be accepted' if harmless else 'must be refused'}")
        return
    if a.only:
        cases = [c for c in cases if re.search(a.only, c[0])]
    if os.path.isdir(a.work):
        shutil.rmtree(a.work)
    os.makedirs(a.work)
    t0 = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        clbc = os.path.abspath(a.clbc)
        results = list(pool.map(lambda c: run_case(clbc, a.work, c), cases))
    wall = time.time() - t0
    n_fail = 0
    for r in results:
        first = r["stderr"].splitlines()[0] if r["stderr"] else ""
        verdict = "FAIL" if r["problems"] else "ok  "
        n_fail += bool(r["problems"])
        print(f"{verdict} {r['name']:45s} exit {r['code']:3d} {r['seconds']:5.1f} s {r['rss_mb']:5.0f} MB  {first[:160]}")
        for prob in r["problems"]:
            print(f"       FAIL {prob}")
        if r["problems"]:
            print("       stderr:\n" + "\n".join("         " + l for l in r["stderr"].splitlines()[:40]))
    accepted = [r for r in results if r["code"] == 0]
    print(f"\n{len(results)} cases in {wall:.1f} s on {a.jobs} workers; "
          f"{len(results) - len(accepted)} refused, {len(accepted)} accepted")
    for r in accepted:
        why = f"harmless: {r['harmless']}" if r["harmless"] else "NOT harmless (a failure)"
        print(f"  accepted {r['name']}: {why}")
    for r in results:
        if r["harmless"] and r["code"] != 0 and not r["problems"]:
            print(f"  refused (allowed) {r['name']}: {r['stderr'].splitlines()[0] if r['stderr'] else ''}")
    print("PASS" if n_fail == 0 else f"FAILED: {n_fail} case(s)")
    sys.exit(0 if n_fail == 0 else 1)


if __name__ == "__main__":
    main()
