2
a.png 0 0 1

b.png 1 0 1
