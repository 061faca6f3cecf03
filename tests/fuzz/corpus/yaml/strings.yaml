output:
  write_text: yes
  name: "a\u0001"
