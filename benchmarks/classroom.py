"""A class of simulated students on a real JupyterHub on loopback (``make classroom``).

Starts JupyterHub in the reader's image (classroom/requirements.txt: requirements/reader.txt,
what binder/ installs, plus JupyterHub) with configurable-http-proxy (npm,
pinned in classroom/package-lock.json), the DummyAuthenticator and SimpleLocalProcessSpawner
(every student's server is a local process in its own home folder; no system users needed, so
it runs as root, which is why the servers get ``--allow-root``). An admin service token creates
the students and a token for each through the hub's REST API. Then all students at once, one
thread each:

1. start their server through the REST API and wait until the hub reports it ready;
2. open the book's JupyterHub launch link (``hub/user-redirect/git-pull?...``, what the rocket
   menu of a page links to) with ``repo`` a ``file://`` clone of this repository, and pull it
   through nbgitpuller's API, as the page that link opens does;
3. open the chapter as a notebook through the contents API (jupytext reads the ``.md``),
   start a session (a kernel of their own) and execute every code cell over the kernel's
   websocket, failing on an error or on a cell that gets no reply in ``--cell-timeout``.

Printed per student: success, seconds to a ready server, seconds to execute the chapter, and the
memory of their server plus kernel after the chapter ran (RSS, and PSS, which shares the pages
of common libraries among the processes using them), and the peak RSS (the processes' high-water
marks); then the capacity line from the mean RSS after the run, with 1 GB = 2**30 bytes and the
hub and proxy counted once, and the same from the peak, which is what a class running the
same cells at the same moment needs.

Two rules keep a class from hanging. A student's client fails at once when the server reports
its kernel "restarting" or "dead" (a kernel killed for memory is restarted by its server, and
the fresh kernel never answers the request the dead one took with it). And kernels talk to
their servers over IPC (Unix sockets, ``--transport ipc``, the default): over TCP each server
picks its kernel's five ports by binding port 0 and releasing it, and nothing stops two servers
starting kernels at the same moment from picking the same number (``--transport tcp`` is kept
for comparison).

Everything started here carries ``FLIGHTLIB_CLASSROOM=<run id>`` in its environment; on the way
out (normal end, an error, Ctrl-C or SIGTERM) the servers are stopped through the hub, the hub is
stopped (it stops its proxy), and any process still carrying the run id is killed.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import quote, urlencode

import psutil
import requests

ROOT = Path(__file__).resolve().parent.parent
MARKER = "FLIGHTLIB_CLASSROOM"
GIB = 2**30


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def websocket_message(frame: str | bytes) -> dict:
    """A Jupyter message from one frame of the kernel's websocket (the server's default
    protocol): a message without buffers is a text frame of JSON; one with buffers (an
    ipywidgets Image's bytes, say) is a binary frame, decoded by jupyter_server's own
    ``deserialize_binary_message``."""
    if isinstance(frame, str):
        return json.loads(frame)
    from jupyter_server.services.kernels.connection.base import deserialize_binary_message

    return deserialize_binary_message(frame)


@dataclass
class Student:
    name: str
    token: str = ""
    ok: bool = False
    ready_s: float = math.nan
    pull_s: float = math.nan
    execute_s: float = math.nan
    cells: int = 0
    rss: int = 0
    pss: int = 0
    peak: int = 0
    error: str = ""
    log: list[str] = field(default_factory=list)


class Classroom:
    def __init__(self, args):
        self.args = args
        self.run_id = uuid.uuid4().hex[:12]
        self.workdir = Path(args.workdir).resolve() / self.run_id
        # kernels' IPC sockets live in the runtime folder: a short path (sun_path has 108 bytes)
        self.runtime = Path(f"/tmp/classroom-{self.run_id}")
        self.venv_bin = Path(sys.executable).parent
        self.port = _free_port()
        self.base = f"http://127.0.0.1:{self.port}"
        self.admin_token = secrets.token_hex(32)
        self.hub: subprocess.Popen | None = None
        self.students: list[Student] = []

    # -- set-up ---------------------------------------------------------------------------
    def prepare(self) -> None:
        import yaml

        config = yaml.safe_load((ROOT / "book" / "_config.yml").read_text())
        # the clone is named like the published repository, so the book's launch link (which
        # opens lab/tree/<repository name>/<chapter>) points into it unchanged
        self.repo_name = config["repository"]["url"].rstrip("/").split("/")[-1]
        self.workdir.mkdir(parents=True)
        self.runtime.mkdir()
        self.source = self.workdir / "source" / self.repo_name
        branch = subprocess.run(["git", "rev-parse", "--abbrev-ref", "HEAD"], cwd=ROOT,
                                capture_output=True, text=True, check=True).stdout.strip()
        subprocess.run(["git", "clone", "--quiet", "--bare", "--branch", branch, str(ROOT),
                        str(self.source)], check=True)
        self.branch = branch
        self.repo_url = self.source.as_uri()
        chapter = f"chapters/{self.args.chapter}.md"
        if not (ROOT / chapter).exists():
            raise SystemExit(f"no chapter {chapter}")
        self.chapter = chapter

    def write_config(self) -> Path:
        args = self.args
        singleuser = [str(self.venv_bin / "jupyterhub-singleuser"), "--ServerApp.allow_root=True",
                      f"--KernelManager.transport={args.transport}"]
        lines = [
            "c = get_config()  # noqa",
            "c.JupyterHub.ip = '127.0.0.1'",
            f"c.JupyterHub.port = {self.port}",
            "c.JupyterHub.hub_ip = '127.0.0.1'",
            f"c.JupyterHub.hub_port = {_free_port()}",
            f"c.ConfigurableHTTPProxy.api_url = 'http://127.0.0.1:{_free_port()}'",
            f"c.ConfigurableHTTPProxy.command = [{str(Path(args.proxy).resolve())!r}]",
            f"c.ConfigurableHTTPProxy.auth_token = {secrets.token_hex(32)!r}",
            f"c.JupyterHub.db_url = 'sqlite:///{self.workdir / 'jupyterhub.sqlite'}'",
            f"c.JupyterHub.cookie_secret_file = {str(self.workdir / 'cookie_secret')!r}",
            f"c.JupyterHub.pid_file = {str(self.workdir / 'jupyterhub.pid')!r}",
            "c.JupyterHub.cleanup_servers = True",
            "c.JupyterHub.concurrent_spawn_limit = 0",
            "c.JupyterHub.active_server_limit = 0",
            "c.JupyterHub.authenticator_class = 'dummy'",
            "c.Authenticator.allow_all = True",
            "c.JupyterHub.spawner_class = 'simple'",
            f"c.SimpleLocalProcessSpawner.home_dir_template = "
            f"{str(self.workdir / 'homes' / '{username}')!r}",
            f"c.Spawner.cmd = {singleuser!r}",
            "c.Spawner.default_url = '/lab'",
            f"c.Spawner.start_timeout = {args.timeout}",
            f"c.Spawner.http_timeout = {args.timeout}",
            "c.Spawner.environment = {",
            f"    {MARKER!r}: {self.run_id!r},",
            f"    'JUPYTER_RUNTIME_DIR': lambda spawner: {str(self.runtime)!r} + '/' + "
            "spawner.user.name,",
            "}",
            "c.JupyterHub.services = [{'name': 'classroom-admin', "
            f"'api_token': {self.admin_token!r}}}]",
            "c.JupyterHub.load_roles = [{'name': 'admin', 'services': ['classroom-admin']}]",
        ]
        path = self.workdir / "jupyterhub_config.py"
        path.write_text("\n".join(lines) + "\n")
        return path

    def start_hub(self) -> None:
        config = self.write_config()
        env = {**os.environ, MARKER: self.run_id,
               "PATH": f"{self.venv_bin}{os.pathsep}{os.environ['PATH']}"}
        self.hub_log = open(self.workdir / "hub.log", "w")  # closed in stop()
        self.hub = subprocess.Popen([str(self.venv_bin / "jupyterhub"), "-f", str(config)],
                                    cwd=self.workdir, env=env, stdout=self.hub_log,
                                    stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.monotonic() + self.args.timeout
        while time.monotonic() < deadline:
            if self.hub.poll() is not None:
                raise RuntimeError(f"the hub exited ({self.hub.returncode}): {self.hub_log.name}")
            try:
                if requests.get(f"{self.base}/hub/api/", timeout=5).ok:
                    return
            except requests.ConnectionError:
                pass
            time.sleep(0.5)
        raise RuntimeError("the hub did not answer in time")

    def admin(self, method: str, path: str, timeout: float = 60, **kwargs) -> requests.Response:
        r = requests.request(method, f"{self.base}/hub/api{path}", timeout=timeout,
                             headers={"Authorization": f"token {self.admin_token}"}, **kwargs)
        r.raise_for_status()
        return r

    def create_students(self) -> None:
        names = [f"student{k:02d}" for k in range(1, self.args.students + 1)]
        self.admin("POST", "/users", json={"usernames": names})
        for name in names:
            token = self.admin("POST", f"/users/{name}/tokens",
                               json={"note": "classroom benchmark", "expires_in": 7200}).json()
            self.students.append(Student(name, token["token"]))

    # -- one student ------------------------------------------------------------------------
    def _as(self, student: Student) -> requests.Session:
        s = requests.Session()
        s.headers["Authorization"] = f"token {student.token}"
        return s

    def lesson(self, student: Student, go: threading.Event) -> None:
        try:
            go.wait()
            self._lesson(student)
            student.ok = True
        except Exception as exc:  # reported in the table, not raised: the others go on
            student.error = f"{type(exc).__name__}: {exc}"[:300]

    def _lesson(self, st: Student) -> None:
        http = self._as(st)
        user = f"{self.base}/user/{st.name}"
        t0 = time.perf_counter()
        r = http.post(f"{self.base}/hub/api/users/{st.name}/server", timeout=60)
        if r.status_code not in (201, 202):
            raise RuntimeError(f"server start answered {r.status_code}: {r.text[:200]}")
        deadline = time.monotonic() + self.args.timeout
        while True:
            model = http.get(f"{self.base}/hub/api/users/{st.name}", timeout=60).json()
            server = model.get("servers", {}).get("", {})
            if server.get("ready"):
                break
            if time.monotonic() > deadline:
                raise TimeoutError(f"server not ready after {self.args.timeout} s")
            if not model.get("pending") and not server:
                raise RuntimeError("the server stopped while starting (see hub.log)")
            time.sleep(0.5)
        st.ready_s = time.perf_counter() - t0

        # the launch link of the book's JupyterHub button, with this machine's clone as repo,
        # followed as a browser does: the hub's login form (any password: DummyAuthenticator),
        # then the redirects to the student's server and its OAuth hand-shake with the hub
        t1 = time.perf_counter()
        query = urlencode({"repo": self.repo_url, "branch": self.branch,
                           "urlpath": f"lab/tree/{self.repo_name}/{self.chapter}"}, safe="/")
        browser = requests.Session()
        form = browser.get(f"{self.base}/hub/login", timeout=60)
        xsrf = re.search(r'name="_xsrf"\s+value="([^"]+)"', form.text)
        login = browser.post(f"{self.base}/hub/login", timeout=60, data={
            "username": st.name, "password": "any", "_xsrf": xsrf[1] if xsrf else ""})
        if not login.ok or "jupyterhub-session-id" not in browser.cookies:
            raise RuntimeError(f"login answered {login.status_code} at {login.url}")
        page = browser.get(f"{self.base}/hub/user-redirect/git-pull?{query}", timeout=120)
        if not (page.ok and f"/user/{st.name}/git-pull" in page.url):
            raise RuntimeError(f"launch link answered {page.status_code} at {page.url}")
        pull = http.get(f"{user}/git-pull/api", stream=True, timeout=self.args.timeout,
                        params={"repo": self.repo_url, "branch": self.branch,
                                "targetpath": self.repo_name})
        phase = None
        for line in pull.iter_lines(decode_unicode=True):
            if line and line.startswith("data:"):
                event = json.loads(line[5:])
                phase = event.get("phase")
                if phase == "error":
                    raise RuntimeError(f"nbgitpuller: {event.get('message')}")
                if phase == "finished":
                    break
        if phase != "finished":
            raise RuntimeError("nbgitpuller did not finish")
        st.pull_s = time.perf_counter() - t1

        path = f"{self.repo_name}/{self.chapter}"
        nb = http.get(f"{user}/api/contents/{quote(path)}", timeout=120,
                      params={"type": "notebook", "content": "1"})
        nb.raise_for_status()
        cells = [c for c in nb.json()["content"]["cells"]
                 if c["cell_type"] == "code" and "".join(c["source"]).strip()]
        if not cells:
            raise RuntimeError(f"{path} opened with no code cells: not read as a notebook?")
        session = http.post(f"{user}/api/sessions", timeout=120, json={
            "path": path, "type": "notebook", "name": Path(path).name,
            "kernel": {"name": "python3"}})
        session.raise_for_status()
        kernel = session.json()["kernel"]["id"]
        t2 = time.perf_counter()
        self._execute(st, user, kernel, ["".join(c["source"]) for c in cells])
        st.execute_s = time.perf_counter() - t2
        st.cells = len(cells)
        st.rss, st.pss, st.peak = self.memory(st.name)

    def _execute(self, st: Student, user: str, kernel: str, sources: list[str]) -> None:
        import websocket

        session = uuid.uuid4().hex
        url = user.replace("http://", "ws://") + f"/api/kernels/{kernel}/channels"
        # the server answers the hand-shake once the new kernel replies to kernel_info: allow
        # it the cell timeout under load, then poll in 5 s steps so that a hang is reported
        ws = websocket.create_connection(f"{url}?session_id={session}",
                                         timeout=self.args.cell_timeout,
                                         header=[f"Authorization: token {st.token}"])
        ws.settimeout(5)
        try:
            for k, code in enumerate(sources):
                msg_id = uuid.uuid4().hex
                ws.send(json.dumps({
                    "channel": "shell", "buffers": [], "metadata": {}, "parent_header": {},
                    "header": {"msg_id": msg_id, "msg_type": "execute_request",
                               "session": session, "username": st.name, "version": "5.3",
                               "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())},
                    "content": {"code": code, "silent": False, "store_history": True,
                                "user_expressions": {}, "allow_stdin": False,
                                "stop_on_error": True}}))
                reply = idle = None
                deadline = time.monotonic() + self.args.cell_timeout
                while reply is None or idle is None:
                    if time.monotonic() > deadline:
                        state = requests.get(f"{user}/api/kernels/{kernel}", timeout=30, headers={
                            "Authorization": f"token {st.token}"}).json()
                        raise TimeoutError(
                            f"cell {k + 1}: no {'reply' if reply is None else 'idle status'} "
                            f"after {self.args.cell_timeout} s; the kernel says "
                            f"{state.get('execution_state')!r}")
                    try:
                        msg = websocket_message(ws.recv())
                    except websocket.WebSocketTimeoutException:
                        continue
                    kind = msg["header"]["msg_type"]
                    state = msg["content"].get("execution_state") if kind == "status" else None
                    if state in ("restarting", "dead"):
                        # the server's restarter saw the kernel process die (on this machine:
                        # the process killed by the system's out-of-memory killer); the request
                        # in flight is lost, and the new kernel would sit idle for ever
                        raise RuntimeError(f"cell {k + 1}: the kernel died and the server "
                                           f"reported it {state!r} (out of memory? see dmesg)")
                    if msg.get("parent_header", {}).get("msg_id") != msg_id:
                        continue
                    if kind == "execute_reply":
                        reply = msg["content"]
                    elif kind == "status" and msg["content"]["execution_state"] == "idle":
                        idle = msg
                if reply.get("status") != "ok":
                    raise RuntimeError(f"cell {k + 1}: {reply.get('ename')}: "
                                       f"{reply.get('evalue')}")
        finally:
            ws.close()

    def memory(self, name: str | None) -> tuple[int, int, int]:
        """RSS, PSS and peak RSS summed over this run's processes of a student.

        ``name=None``: the processes that belong to no student (the hub and its proxy). The peak
        is each process's high-water mark (VmHWM): the kernel's comes from the chapter's most
        memory-hungry cell, which every student runs at about the same time in a class.
        """
        rss = pss = peak = 0
        for proc in psutil.process_iter(["pid"]):
            try:
                env = proc.environ()
                if env.get(MARKER) != self.run_id or env.get("JUPYTERHUB_USER") != name:
                    continue
                if proc.name() == "git":
                    continue
                info = proc.memory_full_info()
                status = Path(f"/proc/{proc.pid}/status").read_text()
                hwm = next(int(line.split()[1]) * 1024 for line in status.splitlines()
                           if line.startswith("VmHWM:"))
                rss += info.rss
                pss += info.pss
                peak += hwm
            except (psutil.NoSuchProcess, psutil.AccessDenied, psutil.ZombieProcess,
                    FileNotFoundError, StopIteration):
                continue
        return rss, pss, peak

    # -- the whole class --------------------------------------------------------------------
    def run(self) -> int:
        self.prepare()
        print(f"classroom: {self.args.students} students, chapter {self.chapter}, kernels over "
              f"{self.args.transport}, hub at {self.base}, work in {self.workdir}", flush=True)
        t0 = time.perf_counter()
        self.start_hub()
        print(f"hub and proxy up in {time.perf_counter() - t0:.1f} s", flush=True)
        self.create_students()
        go = threading.Event()
        threads = [threading.Thread(target=self.lesson, args=(st, go), daemon=True)
                   for st in self.students]
        for t in threads:
            t.start()
        t1 = time.perf_counter()
        go.set()  # all at once
        for t in threads:
            while t.is_alive():  # short joins, so that Ctrl-C is handled at once
                t.join(0.5)
        wall = time.perf_counter() - t1
        hub_rss, _, _ = self.memory(None)
        return self.report(wall, hub_rss)

    def report(self, wall: float, hub_rss: int) -> int:
        mb = 2**20
        print()
        print(f"{'student':<10} {'ok':<4} {'ready s':>8} {'pull s':>7} {'run s':>7} {'cells':>5} "
              f"{'RSS MB':>7} {'PSS MB':>7} {'peak MB':>8}  error")
        for st in self.students:
            print(f"{st.name:<10} {'yes' if st.ok else 'NO':<4} {st.ready_s:8.1f} {st.pull_s:7.1f} "
                  f"{st.execute_s:7.1f} {st.cells:5d} {st.rss / mb:7.0f} {st.pss / mb:7.0f} "
                  f"{st.peak / mb:8.0f}  {st.error}")
        done = [st for st in self.students if st.ok]
        print(f"\n{len(done)} of {len(self.students)} students succeeded; the class took "
              f"{wall:.1f} s; hub and proxy RSS {hub_rss / mb:.0f} MB")
        if done:
            def mean(key):
                return sum(getattr(st, key) for st in done) / len(done)

            rss, pss, peak = mean("rss"), mean("pss"), mean("peak")
            print(f"per student (server + kernel, after the chapter ran): mean RSS {rss / mb:.0f}"
                  f" MB (PSS {pss / mb:.0f} MB); peak RSS during the chapter {peak / mb:.0f} MB")
            print(f"by RSS (each student's pages counted whole): one GB serves "
                  f"{int(GIB // rss)} students; a class of 60 needs "
                  f"{(60 * rss + hub_rss) / GIB:.1f} GB")
            print(f"by PSS (the libraries' pages shared among the students on one host): one GB "
                  f"serves {int(GIB // pss)} students; a class of 60 needs "
                  f"{(60 * pss + hub_rss) / GIB:.1f} GB")
            # a class runs the same cells at about the same time: size for the peak
            print(f"(at the chapter's peak, all students at once: one GB serves "
                  f"{int(GIB // peak)} students; a class of 60 needs "
                  f"{(60 * peak + hub_rss) / GIB:.1f} GB)")
        return 0 if len(done) == len(self.students) else 1

    # -- tear-down --------------------------------------------------------------------------
    def stop(self) -> None:
        """Stop servers, hub and proxy; kill whatever of this run is left. Never raises."""
        if self.hub is not None and self.hub.poll() is None:
            for st in self.students:  # stop the servers through the hub first
                try:
                    self.admin("DELETE", f"/users/{st.name}/server", timeout=10)
                except Exception:  # the sweep below catches what this misses
                    pass
            try:
                self.hub.send_signal(signal.SIGTERM)  # the hub stops its proxy and servers
                self.hub.wait(30)
            except Exception:
                try:
                    os.killpg(self.hub.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
        if getattr(self, "hub_log", None):
            self.hub_log.close()
        left = self.leftovers()
        for proc in left:
            try:
                proc.kill()
            except psutil.NoSuchProcess:
                pass
        psutil.wait_procs(left, timeout=10)
        remaining = self.leftovers()
        shutil.rmtree(self.runtime, ignore_errors=True)
        print(f"shut down: {len(left)} stray process(es) killed, {len(remaining)} left running",
              flush=True)

    def leftovers(self) -> list[psutil.Process]:
        found = []
        for proc in psutil.process_iter(["pid"]):
            try:
                if proc.pid != os.getpid() and proc.environ().get(MARKER) == self.run_id:
                    found.append(proc)
            except (psutil.NoSuchProcess, psutil.AccessDenied, psutil.ZombieProcess):
                continue
        return found


def _interrupted(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--students", type=int, default=8)
    parser.add_argument("--chapter", default="01-transforms", help="stem of chapters/NN-name.md")
    parser.add_argument("--proxy", required=True, help="the configurable-http-proxy executable")
    parser.add_argument("--workdir", default=str(ROOT / "build" / "classroom" / "run"))
    parser.add_argument("--transport", choices=("ipc", "tcp"), default="ipc")
    parser.add_argument("--timeout", type=int, default=900, help="seconds for a server start")
    parser.add_argument("--cell-timeout", type=int, default=600)
    args = parser.parse_args(argv)
    if args.students < 1:
        parser.error("--students must be at least 1")
    room = Classroom(args)
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, _interrupted)
    try:
        return room.run()
    except KeyboardInterrupt as exc:
        print(f"\ninterrupted ({str(exc) or 'Ctrl-C'}): shutting the class down", flush=True)
        return 130
    finally:
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C must not stop the clean-up
        room.stop()


if __name__ == "__main__":
    sys.exit(main())
