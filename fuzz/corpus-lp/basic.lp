3
img 1.jpg 0.1 0.2 0.97
b.png -0.5 0.3 0.8
/abs/c.png 0 0 1
