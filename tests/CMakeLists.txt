# End-to-end tests on rendered sequences (issue 8).
