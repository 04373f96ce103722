#!/usr/bin/env python3
"""A chat-completions endpoint for the LLM tests: POST /v1/chat/completions answers by the request's
"model", which names the scenario. Listens on 127.0.0.1 at a free port, written to PORT_FILE. Logs one
line per request to LOG_FILE: the scenario, the request number and whether the bearer token matched
EXPECTED_KEY (the key itself is never written)."""
import json
import sys
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

port_file, log_file, expected_key = sys.argv[1], sys.argv[2], sys.argv[3]
counts = {}
GOOD = {"actions": [{"text": "run", "location": "hot dog stand"}, {"text": "wave goodbye", "duration": 4}]}


def chat(content):
    return json.dumps({"id": "x", "object": "chat.completion",
                       "choices": [{"index": 0, "message": {"role": "assistant", "content": content}}]})


class Handler(BaseHTTPRequestHandler):
    def log_message(self, *args):
        pass

    def do_POST(self):
        length = int(self.headers.get("Content-Length", "0"))
        request = json.loads(self.rfile.read(length) or b"{}")
        scenario = request.get("model", "")
        counts[scenario] = counts.get(scenario, 0) + 1
        auth = self.headers.get("Authorization", "") == "Bearer " + expected_key
        with open(log_file, "a") as f:
            f.write("%s %d auth=%s path=%s\n" % (scenario, counts[scenario], "ok" if auth else "no", self.path))
        status, body = 200, None
        if self.path != "/v1/chat/completions":
            status, body = 404, "not found"
        elif scenario == "good":
            body = chat(json.dumps(GOOD))
        elif scenario == "prose":
            body = chat("Here you go!\n```json\n" + json.dumps(GOOD) + "\n```\nHave fun.")
        elif scenario == "invalid-then-good":
            body = chat("{\"actions\": [{\"text\": \"run\",]}" if counts[scenario] == 1 else json.dumps(GOOD))
        elif scenario == "wrong-schema":
            body = chat(json.dumps({"steps": [{"do": "run"}]}))
        elif scenario == "error500":
            status, body = 500, "internal server error"
        elif scenario == "timeout":
            time.sleep(4)
            body = chat(json.dumps(GOOD))
        else:
            status, body = 400, "unknown scenario"
        data = body.encode()
        self.send_response(status)
        self.send_header("Content-Type", "application/json" if status == 200 else "text/plain")
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        try:
            self.wfile.write(data)
        except (BrokenPipeError, ConnectionResetError):
            pass


server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
with open(port_file + ".partial", "w") as f:
    f.write(str(server.server_address[1]))
import os
os.replace(port_file + ".partial", port_file)
server.serve_forever()
