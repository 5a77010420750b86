"""mitralsph-client: the service from a shell.

Exit codes (for scripts):
  0  done (for watch: the job succeeded)
  1  the job failed or was cancelled (watch, submit --wait)
  2  bad usage or an unreadable input file
  3  the server answered with an error (its problem is printed on stderr)
  4  the server cannot be reached
  5  timed out (watch --timeout)
"""
import argparse
import json
import os
import sys
import tempfile

from .client import Client
from .errors import ApiError, JobTimeout, MitralSPHError, ServerUnreachable, StreamBroken

EXIT_OK, EXIT_JOB_FAILED, EXIT_USAGE, EXIT_API, EXIT_UNREACHABLE, EXIT_TIMEOUT = range(6)


def _print_json(doc):
    json.dump(doc, sys.stdout, indent=2)
    sys.stdout.write("\n")


def _read_json(path):
    try:
        with (sys.stdin if path == "-" else open(path)) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise UsageError(f"cannot read {path}: {e}")


class UsageError(Exception):
    pass


def _job_exit(job):
    return EXIT_OK if job["status"] == "succeeded" else EXIT_JOB_FAILED


def cmd_submit(c, a):
    doc = _read_json(a.scene)
    # A file holding a whole job request ({"scene": ...}) or just the scene.
    scene = doc["scene"] if isinstance(doc, dict) and "scene" in doc else doc
    job = c.submit(scene, priority=a.priority, tags=a.tag or None,
                   idempotency_key=a.idempotency_key)
    print(job["id"])
    if a.wait:
        job = c.wait(job["id"], timeout=a.timeout)
        print(f"{job['id']} {job['status']}", file=sys.stderr)
        return _job_exit(job)
    return EXIT_OK


def cmd_watch(c, a):
    job = c.wait(a.id, timeout=a.timeout, progress=None if not a.quiet else False)
    print(f"{job['id']} {job['status']}")
    if job["status"] == "failed" and job.get("error"):
        print(json.dumps(job["error"], indent=2), file=sys.stderr)
    return _job_exit(job)


def cmd_get(c, a):
    _print_json(c.get(a.id))
    return EXIT_OK


def cmd_list(c, a):
    jobs = c.list(status=a.status, tag=a.tag)
    if a.json:
        _print_json(list(jobs))
        return EXIT_OK
    for j in jobs:
        print(f"{j['id']}  {j['status']:<9}  {100 * j['progress']:5.1f}%  "
              f"{j['created_at']}  {','.join(j['tags'])}")
    return EXIT_OK


def cmd_cancel(c, a):
    job = c.cancel(a.id)
    print(f"{job['id']} {job['status']}" + (" (cancel requested)" if job["status"] == "running"
                                            else ""))
    return EXIT_OK


def cmd_fetch(c, a):
    out = a.output or f"{a.id}.h5"
    c.download(a.id, out)
    print(out)
    return EXIT_OK


def cmd_plot(c, a):
    from .plots import plot_result

    outdir = a.output or "."
    if a.file:
        paths = plot_result(a.file, outdir, stem=a.id)
    else:
        with tempfile.TemporaryDirectory() as tmp:
            h5 = c.download(a.id, os.path.join(tmp, f"{a.id}.h5"))
            paths = plot_result(h5, outdir, stem=a.id)
    for p in paths:
        print(p)
    return EXIT_OK


def cmd_study(c, a):
    doc = _read_json(a.spec)
    if not isinstance(doc, dict) or "base" not in doc:
        raise UsageError(f"{a.spec}: a study file is {{\"base\": scene, \"sweep\": {{...}}}} "
                         "or {\"base\": scene, \"variants\": [...]}")
    s = c.study(doc["base"], sweep=doc.get("sweep"), variants=doc.get("variants"),
                priority=doc.get("priority"), tags=doc.get("tags"), limits=doc.get("limits"),
                idempotency_key=a.idempotency_key)
    print(s["id"])
    if a.wait:
        s = c.wait_study(s["id"], timeout=a.timeout)
        sys.stdout.write(c.study_csv(s["id"]))
    return EXIT_OK


def cmd_table(c, a):
    sys.stdout.write(c.study_csv(a.id))
    return EXIT_OK


def build_parser():
    p = argparse.ArgumentParser(prog="mitralsph-client",
                                description="Client of the MitralSPH simulation service.",
                                epilog=__doc__.split("\n", 2)[2],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--url", default=os.environ.get("MITRALSPH_URL", "http://127.0.0.1:8080"),
                   help="server base URL (env MITRALSPH_URL; default %(default)s)")
    p.add_argument("--token", default=os.environ.get("MITRALSPH_TOKEN"),
                   help="bearer token (env MITRALSPH_TOKEN)")
    p.add_argument("--http-timeout", type=float, default=30.0, help=argparse.SUPPRESS)
    sub = p.add_subparsers(dest="command", required=True)

    s = sub.add_parser("submit", help="submit a scene (JSON file, - for stdin); prints the id")
    s.add_argument("scene")
    s.add_argument("--priority", type=int)
    s.add_argument("--tag", action="append", help="a tag (repeatable)")
    s.add_argument("--idempotency-key")
    s.add_argument("--wait", action="store_true", help="then wait for the job to stop")
    s.add_argument("--timeout", type=float)
    s.set_defaults(func=cmd_submit)

    s = sub.add_parser("watch", help="follow a job to its end (progress bar on a terminal)")
    s.add_argument("id")
    s.add_argument("--timeout", type=float)
    s.add_argument("-q", "--quiet", action="store_true")
    s.set_defaults(func=cmd_watch)

    s = sub.add_parser("get", help="print a job as JSON")
    s.add_argument("id")
    s.set_defaults(func=cmd_get)

    s = sub.add_parser("list", help="list jobs (all pages)")
    s.add_argument("--status")
    s.add_argument("--tag")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=cmd_list)

    s = sub.add_parser("cancel", help="cancel a job")
    s.add_argument("id")
    s.set_defaults(func=cmd_cancel)

    s = sub.add_parser("fetch", help="download a job's HDF5 result (resumes)")
    s.add_argument("id")
    s.add_argument("-o", "--output")
    s.set_defaults(func=cmd_fetch)

    s = sub.add_parser("plot", help="write PNG figures of a job's result")
    s.add_argument("id")
    s.add_argument("-o", "--output", help="folder for the PNGs (default .)")
    s.add_argument("--file", help="use this downloaded result instead of fetching it")
    s.set_defaults(func=cmd_plot)

    s = sub.add_parser("study", help="create a parameter study from a JSON file")
    s.add_argument("spec")
    s.add_argument("--idempotency-key")
    s.add_argument("--wait", action="store_true", help="wait, then print its table as CSV")
    s.add_argument("--timeout", type=float)
    s.set_defaults(func=cmd_study)

    s = sub.add_parser("table", help="print a study's table as CSV")
    s.add_argument("id")
    s.set_defaults(func=cmd_table)
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        c = Client(args.url, token=args.token, timeout=args.http_timeout)
    except ValueError as e:
        print(f"mitralsph-client: {e}", file=sys.stderr)
        return EXIT_USAGE
    try:
        return args.func(c, args)
    except UsageError as e:
        print(f"mitralsph-client: {e}", file=sys.stderr)
        return EXIT_USAGE
    except ApiError as e:
        print(f"mitralsph-client: server error {e}", file=sys.stderr)
        return EXIT_API
    except (ServerUnreachable, StreamBroken) as e:
        print(f"mitralsph-client: {e}", file=sys.stderr)
        return EXIT_UNREACHABLE
    except JobTimeout as e:
        print(f"mitralsph-client: timed out: {e}", file=sys.stderr)
        return EXIT_TIMEOUT
    except MitralSPHError as e:
        print(f"mitralsph-client: {e}", file=sys.stderr)
        return EXIT_API
    except KeyboardInterrupt:
        return 130
    finally:
        c.close()


if __name__ == "__main__":
    sys.exit(main())
