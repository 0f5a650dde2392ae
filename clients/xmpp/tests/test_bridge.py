"""hyselam-xmpp against a real Prosody and a real hyselamd, both started here
on free loopback ports; people are slixmpp clients. From ctest, with
HYSELAMD, HYSELAM_CLI, HYSELAM_XMPP and EXAMPLES set.

Skips with a clear message only when prosody or slixmpp is not installed.
"""

import asyncio
import json
import logging
import os
import shutil
import socket
import subprocess
import tempfile
import time
import unittest

try:
    import slixmpp
except ImportError:  # pragma: no cover
    slixmpp = None

PROSODY = shutil.which("prosody")
PROSODYCTL = shutil.which("prosodyctl")
logging.getLogger("slixmpp").setLevel(logging.CRITICAL)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_port(port, seconds=15):
    deadline = time.time() + seconds
    while time.time() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return True
        time.sleep(0.05)
    return False


def write_prosody_config(directory, port, users):
    """A private Prosody for loopback tests, with `users` registered
    (password: USER-password); returns the config's path."""
    data = os.path.join(directory, "prosody")
    os.makedirs(data)
    path = os.path.join(directory, "prosody.cfg.lua")
    with open(path, "w") as f:
        f.write(f"""
run_as_root = true
data_path = "{data}"
pidfile = "{directory}/prosody.pid"
interfaces = {{ "127.0.0.1" }}
c2s_ports = {{ {port} }}
s2s_ports = {{}}
http_ports = {{}}
https_ports = {{}}
modules_enabled = {{ "roster"; "saslauth"; "disco"; "ping"; "offline"; "presence"; "message" }}
modules_disabled = {{ "s2s"; "tls" }}
c2s_require_encryption = false
allow_unencrypted_plain_auth = true
authentication = "internal_hashed"
network_settings = {{ nagle = false }}
log = {{ info = "{directory}/prosody.log" }}
VirtualHost "localhost"
""")
    for user in users:
        subprocess.run([PROSODYCTL, "--config", path, "register", user, "localhost",
                        user + "-password"], check=True, capture_output=True)
    return path


def write_bridge_config(directory, xmpp_port, server_port, allow, extra=""):
    """hyselam-xmpp's config for the bot bot@localhost; returns its path."""
    password = os.path.join(directory, "bot.password")
    with open(password, "w") as f:
        f.write("bot-password\n")
    path = os.path.join(directory, "bridge.conf")
    with open(path, "w") as f:
        f.write(f"""
jid: "bot@localhost"
password_file: "{password}"
xmpp_host: "127.0.0.1"
xmpp_port: {xmpp_port}
tls: "optional"
server: "127.0.0.1:{server_port}"
""" + "".join(f'allow: "{a}"\n' for a in allow) + extra)
    return path


class Person(slixmpp.ClientXMPP if slixmpp else object):
    """A chat user: sends lines, collects the bot's replies."""

    def __init__(self, jid, password):
        super().__init__(jid, password)
        self.inbox = asyncio.Queue()
        self.ready = asyncio.Event()
        self.add_event_handler("session_start", self._start)
        self.add_event_handler("message", self._message)

    async def _start(self, event):
        self.send_presence()
        await self.get_roster()
        self.ready.set()

    def _message(self, msg):
        if msg["type"] in ("chat", "normal") and msg["body"]:
            self.inbox.put_nowait(msg["body"])

    def say(self, text):
        self.send_message(mto="bot@localhost", mbody=text, mtype="chat")

    async def reply(self, seconds=10, containing=None):
        """The next reply (or the next one containing `containing`)."""
        deadline = time.time() + seconds
        while True:
            left = deadline - time.time()
            if left <= 0:
                raise AssertionError(f"no reply{' with ' + repr(containing) if containing else ''}")
            body = await asyncio.wait_for(self.inbox.get(), left)
            if containing is None or containing in body:
                return body

    async def quiet(self, seconds):
        """What arrives in `seconds` (expected: nothing)."""
        got = []
        end = time.time() + seconds
        while time.time() < end:
            try:
                got.append(await asyncio.wait_for(self.inbox.get(), end - time.time()))
            except asyncio.TimeoutError:
                break
        return got


@unittest.skipIf(PROSODY is None or PROSODYCTL is None or slixmpp is None,
                 "needs prosody and python3-slixmpp (tools/install-deps.sh installs them)")
class BridgeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp()
        cls.processes = []
        cls.xmpp_port = free_port()
        cls.server_port = free_port()
        cls.prosody_config = write_prosody_config(cls.dir, cls.xmpp_port,
                                                  ["bot", "ana", "bo", "eve"])
        cls.start_prosody()
        cls.start_hyselamd()
        cli = [os.environ["HYSELAM_CLI"], "--server", f"127.0.0.1:{cls.server_port}"]
        cls.cli = cli
        examples = os.environ["EXAMPLES"]
        robot = open(os.path.join(examples, "robot.txt")).read().split()
        for name in ("office", "annex"):
            subprocess.run(cli + ["map", "create", name], check=True, capture_output=True)
            subprocess.run(cli + ["map", "upload", name, os.path.join(examples, "floor.yaml")],
                           check=True, capture_output=True)
        for robot_name in ("r1", "r2"):
            subprocess.run(cli + ["robot", "pose", "annex", robot_name] + robot, check=True,
                           capture_output=True)
        subprocess.run(cli + ["robot", "pose", "office", "r1"] + robot, check=True,
                       capture_output=True)
        config = write_bridge_config(cls.dir, cls.xmpp_port, cls.server_port,
                                     ["ana@localhost", "bo@localhost"],
                                     'default_map: "office"\nmax_messages_per_second: 3\n')
        cls.bridge_log = open(os.path.join(cls.dir, "bridge.log"), "w")
        cls.bridge = subprocess.Popen([os.environ["HYSELAM_XMPP"], "--config", config],
                                      stdout=cls.bridge_log, stderr=subprocess.STDOUT)
        cls.loop = asyncio.new_event_loop()
        asyncio.set_event_loop(cls.loop)
        cls.people = {}
        for user in ("ana", "bo", "eve"):
            person = Person(f"{user}@localhost", user + "-password")
            person.connect(("127.0.0.1", cls.xmpp_port), disable_starttls=True)
            cls.people[user] = person
        cls.loop.run_until_complete(asyncio.wait_for(
            asyncio.gather(*(p.ready.wait() for p in cls.people.values())), 20))
        # The bot is online once it answers.
        deadline = time.time() + 20
        while time.time() < deadline:
            cls.people["ana"].say("status")
            try:
                cls.loop.run_until_complete(cls.people["ana"].reply(1))
                break
            except (AssertionError, asyncio.TimeoutError):
                continue

    @classmethod
    def start_prosody(cls):
        cls.prosody_log = open(os.path.join(cls.dir, "prosody.out"), "a")
        cls.prosody = subprocess.Popen([PROSODY, "-F", "--config", cls.prosody_config],
                                       stdout=cls.prosody_log, stderr=subprocess.STDOUT)
        assert wait_for_port(cls.xmpp_port), "prosody did not start"

    @classmethod
    def start_hyselamd(cls):
        cls.hyselamd = subprocess.Popen(
            [os.environ["HYSELAMD"], "--listen", f"127.0.0.1:{cls.server_port}", "--db",
             os.path.join(cls.dir, "h.db"), "--log-level", "warning"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        assert wait_for_port(cls.server_port), "hyselamd did not start"

    @classmethod
    def tearDownClass(cls):
        for person in cls.people.values():
            person.disconnect()
        cls.loop.run_until_complete(asyncio.sleep(0.3))
        if cls.bridge.poll() is None:
            cls.bridge.terminate()
            cls.bridge.wait(20)
        for process in (cls.hyselamd, cls.prosody):
            process.terminate()
            process.wait(20)
        cls.bridge_log.close()
        shutil.rmtree(cls.dir)

    def run_async(self, coroutine):
        return self.loop.run_until_complete(coroutine)

    def ask(self, who, text, containing=None, seconds=10):
        person = self.people[who]
        person.say(text)
        return self.run_async(person.reply(seconds, containing))

    def place_at(self, map_name, x, y):
        out = subprocess.run(self.cli + ["--json", "place", "at", map_name, str(x), str(y)],
                             check=True, capture_output=True, text=True).stdout
        return [w["text"] for w in json.loads(out)["place"].get("words", [])]

    def test_1_a_description_told_in_chat_names_the_rooms(self):
        self.assertIn("You are with r1", self.ask("ana", "I am with r1"))
        text = open(os.path.join(os.environ["EXAMPLES"], "description.txt")).read()
        reply = self.ask("ana", text, containing="named")
        self.assertIn("named 6 places", reply)
        self.assertIn("kitchen", self.place_at("office", 3.1, 10))
        self.assertIn("the red mug is on the table in the kitchen",
                      self.ask("ana", "where is the red mug?", containing="mug").lower())

    def test_2_a_question_answered(self):
        self.assertIn("annex", self.ask("bo", "use map annex"))
        self.assertIn("You are with r1", self.ask("bo", "I am with r1"))
        reply = self.ask("bo", "You are in the corridor. On your left is the kitchen.",
                         containing="named")
        self.assertIn("Which rooms are on your left, from the nearest?", reply)
        answer = self.ask("bo", "that's the pantry", containing="pantry")
        self.assertIn("Thank you", answer)

    def test_3_an_ask_for_name_event_delivered_and_answered(self):
        self.ask("bo", "use map annex")
        self.assertIn("You are with r2", self.ask("bo", "I am with r2"))
        time.sleep(0.5)  # the bridge's watcher is under way
        # r2 drives into a room nobody has named (the one after the pantry).
        places = json.loads(subprocess.run(self.cli + ["--json", "place", "list", "annex"], check=True,
                                           capture_output=True, text=True).stdout)["places"]
        unnamed = [p for p in places if not p.get("words")]
        self.assertTrue(unnamed)
        centre = unnamed[0]["center"]
        subprocess.run(self.cli + ["robot", "pose", "annex", "r2", str(centre["x"]),
                                   str(centre["y"]), "0"], check=True, capture_output=True)
        question = self.run_async(self.people["bo"].reply(10, containing="no name"))
        self.assertIn("r2 is in a place that has no name yet", question)
        self.assertIn("Thank you: I named that place Fishbowl",
                      self.ask("bo", "It's the Fishbowl"))
        self.assertIn("Fishbowl", self.place_at("annex", centre["x"], centre["y"]))

    def test_4_a_refused_user_gets_one_answer_and_changes_nothing(self):
        eve = self.people["eve"]
        eve.say("On your left is the hacker den.")
        self.assertIn("Sorry, I only talk", self.run_async(eve.reply(10)))
        eve.say("Are you there?")
        self.assertEqual(self.run_async(eve.quiet(1.5)), [])
        self.assertNotIn("hacker den", subprocess.run(self.cli + ["place", "list", "office"],
                                                      capture_output=True, text=True).stdout)

    def test_5_two_users_at_once(self):
        self.people["ana"].say("which robots are there?")
        self.people["bo"].say("status")
        ana, bo = self.run_async(asyncio.gather(self.people["ana"].reply(10),
                                                self.people["bo"].reply(10)))
        self.assertIn("r1", ana)
        self.assertIn("Map: annex", bo)

    def test_6_a_flood_is_slowed_and_others_are_unaffected(self):
        for _ in range(12):
            self.people["bo"].say("status")
        self.assertIn("Map:", self.ask("ana", "status", containing="Map:"))
        replies = self.run_async(self.people["bo"].quiet(3))
        self.assertTrue(any("Slow down" in r for r in replies), replies)
        self.assertLess(sum("Map:" in r for r in replies), 12)

    def test_7_hyselamd_restarted_mid_conversation(self):
        type(self).hyselamd.terminate()
        type(self).hyselamd.wait(20)
        reply = self.ask("ana", "where is the red mug?", seconds=30)
        self.assertIn("not reachable", reply)
        type(self).start_hyselamd()
        deadline = time.time() + 20
        while True:
            reply = self.ask("ana", "where is the red mug?", seconds=30)
            if "not reachable" not in reply or time.time() > deadline:
                break
            time.sleep(1)
        self.assertIn("kitchen", reply)

    def test_8_long_and_junk_messages(self):
        self.assertIn("too long", self.ask("ana", "x" * 70000, containing="too long"))
        reply = self.ask("ana", "\u2603\u2603 zzzz qqq <b>bold</b> &amp; \ufffd", seconds=10)
        self.assertTrue(reply)

    def test_85_subscription_presence_disco_and_ping(self):
        bo = self.people["bo"]
        bo.register_plugin("xep_0030")
        bo.register_plugin("xep_0199")
        online = asyncio.Event()
        full = []

        def presence(p):
            if p["from"].bare == "bot@localhost" and p["type"] in ("available", ""):
                full.append(p["from"].full)
                online.set()

        bo.add_event_handler("presence_available", presence)
        bo.send_presence(pto="bot@localhost", ptype="subscribe")
        self.run_async(asyncio.wait_for(online.wait(), 10))
        self.assertTrue(full[0].startswith("bot@localhost/"))
        info = self.run_async(bo["xep_0030"].get_info(jid=full[0], timeout=10))
        features = info["disco_info"]["features"]
        self.assertIn("urn:xmpp:ping", features)
        self.assertIn(("client", "bot", None, "HySeLAM map"), info["disco_info"]["identities"])
        self.run_async(bo["xep_0199"].ping(jid=full[0], timeout=10))

    def test_9_the_xmpp_server_restarted(self):
        for person in self.people.values():
            person.disconnect()
        self.run_async(asyncio.sleep(0.3))
        type(self).prosody.terminate()
        type(self).prosody.wait(20)
        type(self).start_prosody()
        ana = Person("ana@localhost", "ana-password")
        ana.connect(("127.0.0.1", self.xmpp_port), disable_starttls=True)
        self.run_async(asyncio.wait_for(ana.ready.wait(), 20))
        self.people["ana"] = ana
        # The bridge comes back by itself (backoff of a few seconds).
        deadline = time.time() + 40
        reply = None
        while reply is None and time.time() < deadline:
            ana.say("status")
            try:
                reply = self.run_async(ana.reply(3))
            except (AssertionError, asyncio.TimeoutError):
                pass
        self.bridge_log.flush()
        self.assertIsNotNone(reply, "the bridge did not come back: " +
                             open(os.path.join(self.dir, "bridge.log")).read()[-1500:] +
                             open(os.path.join(self.dir, "prosody.log")).read()[-3000:])
        self.assertIn("Map:", reply)

    def test_z_sigterm_stops_it_cleanly(self):
        self.bridge.terminate()
        self.assertEqual(self.bridge.wait(20), 0)


if __name__ == "__main__":
    unittest.main()
