#!/usr/bin/env python3
"""An empty S3 endpoint on localhost for the Kubernetes profile's dry run (ctest
Workflow.TheClusterProfilesParse): every object and bucket listing is absent (404 or an empty
list), so Snakemake's dry run sees a bucket with nothing in it and plans every job. Prints the
port, then serves until killed. Not a store: it keeps nothing."""
import http.server
import sys

EMPTY_LIST = (b'<?xml version="1.0" encoding="UTF-8"?><ListBucketResult xmlns="http://s3.amazonaws.com/doc/2006-03-01/">'
              b'<Name>b</Name><KeyCount>0</KeyCount><MaxKeys>1000</MaxKeys><IsTruncated>false</IsTruncated></ListBucketResult>')
NO_KEY = (b'<?xml version="1.0" encoding="UTF-8"?><Error><Code>NoSuchKey</Code>'
          b'<Message>The specified key does not exist.</Message></Error>')


class Handler(http.server.BaseHTTPRequestHandler):
    def log_message(self, *args):
        pass

    def reply(self, code, body=b""):
        self.send_response(code)
        self.send_header("Content-Type", "application/xml")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)

    def do_HEAD(self):
        # A bucket (one path segment) exists; every object is absent.
        self.reply(200 if self.path.strip("/").count("/") == 0 else 404)

    def do_GET(self):
        if "list-type=" in self.path or "prefix=" in self.path:
            self.reply(200, EMPTY_LIST)
        else:
            self.reply(404, NO_KEY)


def main():
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    print(server.server_address[1], flush=True)
    server.serve_forever()


if __name__ == "__main__":
    sys.exit(main())
