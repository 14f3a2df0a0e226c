"""python3 -m lucent.batch: one job over many studies on a Dask cluster.

    python3 -m lucent.batch render STUDY... -o OUT [--preset ct-bone] [--scheduler tcp://host:8786]

Each study (a DICOM folder, a volume file, or every entry of a folder given with --each, or the
lines of a file given with --list) becomes one Dask task that reads it on a worker and writes
OUT/<name>.<ext>: a PNG for render and mip, a folder of PNG frames for turntable, a volume for
convert, a JSON summary for stats. Outputs are written atomically and a study whose output
exists is skipped, so an interrupted batch restarts where it stopped. A study that fails does
not stop the batch: its error is collected in OUT/batch-report.json, and the exit code is 2 when
any study failed. Without --scheduler a LocalCluster of --workers processes runs on this machine.
"""

import argparse
import json
import os
import re
import sys
import tempfile
import time

JOBS = ("render", "mip", "turntable", "convert", "stats")
REPORT = "batch-report.json"


def study_name(path, taken):
    """A file-system-safe, unique output name for a study path."""
    base = os.path.basename(os.path.normpath(path))
    for suffix in (".nii.gz", ".ome.zarr", ".nii", ".nrrd", ".nhdr", ".mha", ".mhd", ".dcm"):
        if base.lower().endswith(suffix):
            base = base[: -len(suffix)]
            break
    name = re.sub(r"[^A-Za-z0-9._-]+", "_", base).strip("._") or "study"
    unique, n = name, 2
    while unique in taken:
        unique, n = "%s-%d" % (name, n), n + 1
    taken.add(unique)
    return unique


def output_path(out_dir, name, job, extension):
    suffix = {"render": ".png", "mip": ".png", "turntable": "", "stats": ".json"}
    return os.path.join(out_dir, name + (extension if job == "convert" else suffix[job]))


def write_atomically(path, data):
    folder = os.path.dirname(path)
    fd, temporary = tempfile.mkstemp(prefix=".lucent-", dir=folder)
    try:
        with os.fdopen(fd, "wb") as out:
            out.write(data)
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise


def run_study(study, output, job, options):
    """One task, on a worker: read the study, do the job, write its output. Returns a result
    dict; a failure is reported in it, never raised, so the batch goes on."""
    import lucent

    started = time.monotonic()
    try:
        volume = lucent.open(study, threads=options["threads"])
        render = {"size": options["size"], "threads": options["threads"]}
        if options["preset"]:
            render["preset"] = options["preset"]
        if job == "render":
            lucent.save_png(lucent.render(volume, **render), output)
        elif job == "mip":
            lucent.save_png(lucent.render(volume, mode="mip", **render), output)
        elif job == "turntable":
            frames = options["frames"]
            staging = tempfile.mkdtemp(prefix=".lucent-", dir=os.path.dirname(output))
            for k in range(frames):
                image = lucent.render(volume, azimuth=360.0 * k / frames, **render)
                lucent.save_png(image, os.path.join(staging, "frame_%03d.png" % k))
            os.replace(staging, output)  # the whole folder appears at once
        elif job == "convert":
            lucent.write(volume, output)
        else:
            low, high = volume.range
            summary = {"dims": list(volume.dims), "spacing": list(volume.spacing),
                       "origin": list(volume.origin), "modality": volume.modality,
                       "dtype": str(volume.dtype), "range": [low, high],
                       "mean": float(volume.array.mean(dtype="float64"))}
            write_atomically(output, (json.dumps(summary, indent=2) + "\n").encode())
        return {"study": study, "output": output, "status": "done",
                "seconds": round(time.monotonic() - started, 3)}
    except lucent.Error as error:
        return {"study": study, "status": "failed", "error": str(error), "code": error.code}
    except Exception as error:  # a worker must report, not die: anything else is a bug here
        return {"study": study, "status": "failed", "error": "%s: %s" % (type(error).__name__,
                                                                          error), "code": "internal"}


def studies_from(args):
    studies = list(args.studies)
    for folder in args.each or []:
        if not os.path.isdir(folder):
            raise SystemExit("lucent batch: --each %s: not a folder" % folder)
        studies += sorted(os.path.join(folder, entry) for entry in os.listdir(folder)
                          if not entry.startswith("."))
    for listing in args.list or []:
        try:
            with open(listing, encoding="utf-8") as lines:
                studies += [line.strip() for line in lines if line.strip() and
                            not line.startswith("#")]
        except OSError as error:
            raise SystemExit("lucent batch: --list %s: %s" % (listing, error.strerror))
    if not studies:
        raise SystemExit("lucent batch: no studies given (paths, --each FOLDER or --list FILE)")
    return studies


def parse_args(argv):
    parser = argparse.ArgumentParser(prog="python3 -m lucent.batch", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("job", choices=JOBS, help="what to make of each study")
    parser.add_argument("studies", nargs="*", help="DICOM folders or volume files")
    parser.add_argument("-o", "--output", required=True, help="output folder (created)")
    parser.add_argument("--each", action="append", metavar="FOLDER",
                        help="every entry of FOLDER is a study (repeatable)")
    parser.add_argument("--list", action="append", metavar="FILE",
                        help="a text file with one study path per line (repeatable)")
    parser.add_argument("--preset", default="", help="render preset (default: by modality)")
    parser.add_argument("--size", default="512x512", help="image size WxH (default 512x512)")
    parser.add_argument("--frames", type=int, default=36, help="turntable frames, 1..3600")
    parser.add_argument("--format", default=".nii.gz", dest="extension",
                        choices=(".nii.gz", ".nii", ".nrrd", ".mha", ".ome.zarr"),
                        help="convert: output format (default .nii.gz)")
    parser.add_argument("--scheduler", help="a running Dask scheduler, e.g. tcp://host:8786")
    parser.add_argument("--workers", type=int, default=0,
                        help="LocalCluster worker processes (default: one per core)")
    parser.add_argument("--threads", type=int, default=1,
                        help="threads per study on a worker (default 1: one study per core)")
    args = parser.parse_args(argv)
    match = re.fullmatch(r"(\d{1,5})x(\d{1,5})", args.size)
    if not match or not all(1 <= int(v) <= 16384 for v in match.groups()):
        parser.error("--size must be WxH, 1..16384 each, not %r" % args.size)
    args.size = (int(match.group(1)), int(match.group(2)))
    if not 1 <= args.frames <= 3600:
        parser.error("--frames must be 1..3600")
    if args.workers < 0 or args.workers > 1024:
        parser.error("--workers must be 0 (one per core) to 1024")
    if not 0 <= args.threads <= 1024:
        parser.error("--threads must be 0 (all cores) to 1024")
    return args


def progress(done, total, failed):
    sys.stderr.write("\rlucent batch: %d/%d studies, %d failed" % (done, total, failed))
    sys.stderr.flush()


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    studies = studies_from(args)
    try:
        os.makedirs(args.output, exist_ok=True)
    except OSError as error:
        raise SystemExit("lucent batch: -o %s: %s" % (args.output, error.strerror or error))
    taken = {os.path.splitext(REPORT)[0]}
    plan = [(study, output_path(args.output, study_name(study, taken), args.job, args.extension))
            for study in studies]
    todo = [(s, o) for s, o in plan if not os.path.exists(o)]
    results = [{"study": s, "output": o, "status": "skipped (output exists)"}
               for s, o in plan if os.path.exists(o)]
    options = {"threads": args.threads, "size": args.size, "preset": args.preset,
               "frames": args.frames}

    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if args.scheduler:
        try:
            client = Client(args.scheduler, timeout="20s")
        except OSError as error:
            raise SystemExit("lucent batch: --scheduler %s: %s" % (args.scheduler, error))
    else:
        workers = args.workers or os.cpu_count() or 1
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        futures = [client.submit(run_study, s, o, args.job, options, pure=False) for s, o in todo]
        failed = 0
        progress(0, len(todo), 0)
        for done, future in enumerate(as_completed(futures), 1):
            result = future.result()
            failed += result["status"] == "failed"
            results.append(result)
            progress(done, len(todo), failed)
        sys.stderr.write("\n")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()

    results.sort(key=lambda r: r["study"])
    report = {"job": args.job, "studies": len(plan), "done": sum(r["status"] == "done" for r in results),
              "failed": sum(r["status"] == "failed" for r in results),
              "skipped": sum(r["status"].startswith("skipped") for r in results), "results": results}
    write_atomically(os.path.join(args.output, REPORT), (json.dumps(report, indent=2) + "\n").encode())
    for r in results:
        if r["status"] == "failed":
            sys.stderr.write("lucent batch: %s\n" % r["error"])
    print("lucent batch: %d done, %d skipped, %d failed; report %s" % (
        report["done"], report["skipped"], report["failed"], os.path.join(args.output, REPORT)))
    return 2 if report["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
