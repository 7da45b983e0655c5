- macro: m
  condition:
    (a in (-1, 1) and b in (
"/usr/local/bin/x.sh",
    "-c r"
    )  ) 