"""hyselam_client against a real hyselamd on 127.0.0.1:0 (from ctest:
PYTHONPATH=build/python, HYSELAMD=the daemon)."""

import os
import shutil
import subprocess
import tempfile
import threading
import time
import unittest

import grpc

from hyselam_client import Client, Error


class Daemon:
    """hyselamd on 127.0.0.1:0 with its own database, stopped with SIGTERM."""

    def __init__(self, directory, *extra):
        port_file = os.path.join(directory, "port")
        self.log_path = os.path.join(directory, "hyselamd.log")
        self.log = open(self.log_path, "w")
        self.process = subprocess.Popen(
            [os.environ["HYSELAMD"], "--listen", "127.0.0.1:0", "--db",
             os.path.join(directory, "h.db"), "--port-file", port_file, *extra],
            stdout=self.log, stderr=subprocess.STDOUT)
        deadline = time.time() + 30
        while time.time() < deadline:
            if os.path.exists(port_file):
                with open(port_file) as f:
                    text = f.read().strip()
                if text:
                    self.address = "127.0.0.1:" + text
                    return
            if self.process.poll() is not None:
                raise RuntimeError("hyselamd exited: " + open(self.log_path).read())
            time.sleep(0.02)
        raise RuntimeError("hyselamd did not start")

    def stop(self):
        self.process.terminate()
        self.process.wait(30)
        self.log.close()


def square(x, y, size=4.0):
    return [(x, y), (x + size, y), (x + size, y + size), (x, y + size)]


class ClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.mkdtemp()
        cls.daemon = Daemon(cls.directory)
        cls.client = Client(cls.daemon.address)
        cls.client.create_map("office")
        # corridor | kitchen | lab in a row, doors between them.
        cls.client.add_place("office", "corridor", square(0, 0))
        cls.client.add_place("office", "kitchen", square(4, 0))
        cls.client.add_place("office", "lab", square(8, 0))
        cls.client.connect("office", "corridor", "kitchen", door=(4, 2))
        cls.client.connect("office", "kitchen", "lab", door=(8, 2))

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.daemon.stop()
        shutil.rmtree(cls.directory)

    def test_place_at_and_route(self):
        place = self.client.place_at("office", 5.0, 1.0)
        self.assertEqual(place.name, "kitchen")
        self.assertAlmostEqual(place.area, 16.0, places=3)
        route = self.client.route("office", "corridor", "lab")
        self.assertEqual([p.name for p in route.places], ["corridor", "kitchen", "lab"])
        self.assertGreater(route.length, 7.9)

    def test_tell_then_where_is(self):
        reply = self.client.tell("office", "There is a red mug on the table in the lab.")
        self.assertIn("mug", reply.text)
        locations = self.client.where_is("office", "mug")
        self.assertEqual(len(locations), 1)
        self.assertEqual(locations[0].place.name, "lab")
        self.assertIn("lab", locations[0].sentence)

    def test_errors_carry_the_grpc_code(self):
        with self.assertRaises(Error) as caught:
            self.client.place_at("no such map", 1, 1)
        self.assertEqual(caught.exception.code, grpc.StatusCode.NOT_FOUND)
        self.assertEqual(caught.exception.method, "PlaceAt")
        with self.assertRaises(Error) as caught:
            self.client.place_at("office", 100, 100)
        self.assertEqual(caught.exception.code, grpc.StatusCode.NOT_FOUND)
        with self.assertRaises(Error) as caught:
            self.client.tell("office", "")
        self.assertEqual(caught.exception.code, grpc.StatusCode.INVALID_ARGUMENT)

    def test_watch_sees_a_change(self):
        seen = []
        done = threading.Event()

        def follow():
            for event in self.client.watch("office"):
                if event.HasField("delta"):
                    for place in event.delta.places_changed:
                        for word in place.words:
                            seen.append(word.text)
                    if "pantry" in seen:
                        done.set()
                        return

        thread = threading.Thread(target=follow, daemon=True)
        thread.start()
        time.sleep(0.3)
        self.client.add_place("office", "pantry", square(12, 0))
        self.assertTrue(done.wait(10), seen)

    def test_places_and_unnamed(self):
        names = {p.name for p in self.client.places("office")}
        self.assertTrue({"corridor", "kitchen", "lab"} <= names, names)
        self.assertEqual(self.client.unnamed("office"), [])


@unittest.skipIf(shutil.which("openssl") is None, "needs the openssl command (apt install openssl)")
class SecureClientTest(unittest.TestCase):
    def test_tls_and_a_token(self):
        directory = tempfile.mkdtemp()
        try:
            cert, key = os.path.join(directory, "c.pem"), os.path.join(directory, "k.pem")
            subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days",
                            "2", "-subj", "/CN=localhost", "-addext",
                            "subjectAltName=DNS:localhost,IP:127.0.0.1", "-keyout", key,
                            "-out", cert], check=True, capture_output=True)
            made = subprocess.run([os.environ["HYSELAMD"], "--new-token", "planner", "planner"],
                                  check=True, capture_output=True, text=True).stdout.split("\n")
            token, line = made[1].strip(), made[3].strip()
            tokens = os.path.join(directory, "tokens")
            with open(tokens, "w") as f:
                f.write(line + "\n")
            daemon = Daemon(directory, "--tls-cert", cert, "--tls-key", key, "--tokens", tokens)
            try:
                with Client(daemon.address, token=token, root_cert=cert) as client:
                    self.assertEqual(client.maps(), [])
                    with self.assertRaises(Error) as caught:
                        client.create_map("office")
                    self.assertEqual(caught.exception.code, grpc.StatusCode.PERMISSION_DENIED)
                with Client(daemon.address, root_cert=cert) as anonymous:
                    with self.assertRaises(Error) as caught:
                        anonymous.maps()
                    self.assertEqual(caught.exception.code, grpc.StatusCode.UNAUTHENTICATED)
            finally:
                daemon.stop()
        finally:
            shutil.rmtree(directory)


if __name__ == "__main__":
    unittest.main()
