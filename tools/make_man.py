#!/usr/bin/env python3
"""Writes docs/otvec.1 from `otvec --help` (the options, by group, with their descriptions) and
the page's own text (description, examples, exit status). Run after changing an option:

    tools/make_man.py build/otvec docs/otvec.1
"""
import re
import subprocess
import sys


def esc(t):
    return t.replace("\\", "\\\\").replace("-", "\\-")


def options(binary):
    """(group, option, description) of every option the help lists, in order."""
    entries, group, cur = [], None, None
    for line in subprocess.run([binary, "--help"], capture_output=True, text=True, check=True).stdout.split("\n"):
        if line.startswith("Examples"):
            break
        if re.match(r"^[A-Z][A-Za-z ]+:$", line):
            group = line[:-1]
            continue
        m = re.match(r"^  (-\S.*?)(?:\s{2,}(.*))?$", line)
        if m and group and group != "Positionals":
            opt, text = m.group(1).strip(), (m.group(2) or "").strip()
            # An option too long for the column: its text follows after one space, and goes on
            # in lines indented by two.
            long = re.match(r"^(-\S+(?: [A-Z][^ ]*)?) ([a-z(].*)$", opt) if not text else None
            if long:
                opt, text = long.group(1), long.group(2)
            cur = [group, opt, text]
            entries.append(cur)
        elif cur and line.strip() and (line.startswith("      ") or (line.startswith("  ") and not line.lstrip().startswith("-"))):
            cur[2] = (cur[2] + " " + line.strip()).strip()
    return entries


def main(binary, out):
    version = subprocess.run([binary, "--version"], capture_output=True, text=True, check=True).stdout.split()[-1]
    man = [r'.TH OTVEC 1 "" "otvec %s" "User Commands"' % version,
           ".SH NAME", "otvec \\- vectorize line art and point sets by optimal\\-transport reconstruction",
           ".SH SYNOPSIS", ".B otvec", "[\\fIOPTIONS\\fR] \\fIINPUT\\fR...", ".br", ".B otvec compare",
           "\\fIIMAGE\\fR \\fIRESULT.svg\\fR... [\\fIOPTIONS\\fR]",
           ".SH DESCRIPTION", ".B otvec",
           "turns a drawing (PNG, JPEG, TIFF, BMP, PGM/PPM, WebP) or a 2\\-D point set (.xy .xym .txt .csv: "
           "\\fIx y\\fR [\\fImass\\fR] a line) into line art: dark ink becomes mass\\-weighted points, which an "
           "optimal\\-transport simplification (de Goes, Cohen\\-Steiner, Alliez and Desbrun) reconstructs as a few "
           "straight edges; a clean\\-up joins, merges and prunes them, and the exporters write SVG, PDF, PS, EPS, "
           "PNG, segment text, JSON or DXF.",
           "What a file is comes from its bytes, not its name;", ".B \\-",
           "reads an image or a point set from standard input.",
           "Every output is written to a temporary file beside it and renamed into place when complete, so a "
           "failure leaves no partial file.",
           ".PP",
           "The defaults need no tuning: an image is traced at its own stroke widths with a tolerance of one pixel. "
           "The SVG is at the image's size in px (96 dpi), with a title, metadata, a layer a width class and paths "
           "ordered for pen plotters; the DXF is R2000 in mm at \\fB\\-\\-dpi\\fR."]
    entries = options(binary)
    for g in ["Options", "Engine", "Front end", "Exporter"]:
        man.append(".SH " + g.upper())
        for grp, opt, desc in entries:
            if grp == g:
                man += [".TP", ".B " + esc(opt), esc(desc)]
    examples = [("otvec drawing.png", "writes drawing.svg beside it."),
                ("otvec scan.jpg -o scan.pdf --dpi 300", "a PDF at the scan's real size."),
                ("otvec *.png -O out -f svg -f dxf -j 2", "a folder of pages, two at a time; out is made when missing."),
                ("otvec plan.png -o plan.dxf --units in", "DXF in inches, a layer a line width."),
                ("otvec points.xy -n 200 -o shape.svg", "a point set reconstructed with 200 vertices."),
                ("otvec - -f pdf -o - < page.png > page.pdf", "from a pipe to a pipe."),
                ("otvec compare page.png page.svg --run potrace", "scores results (any tool's SVG) against the image.")]
    man.append(".SH EXAMPLES")
    for cmd, what in examples:
        man += [".TP", ".B " + esc(cmd), esc(what)]
    man += [".SH EXIT STATUS", ".TP", ".B 0", "done.", ".TP", ".B 1", "a usage error: nothing was read or written.",
            ".TP", ".B 2", "an input could not be read or vectorized.", ".TP", ".B 3", "an output could not be written.",
            ".PP", "With several inputs the batch goes on past a bad one and ends with the highest code.",
            ".SH SEE ALSO", ".BR potrace (1),", ".BR inkscape (1);",
            "\\fBotvec \\-\\-help\\fR and \\fBotvec compare \\-\\-help\\fR for the same options; the Python module "
            "\\fBotvec\\fR (\\fBpython3 \\-m otvec.batch\\fR for batches)."]
    with open(out, "w") as f:
        f.write("\n".join(man) + "\n")


if __name__ == "__main__":
    main(*sys.argv[1:3])
