stages:
 atages:
 a atages:... r"
