# issue 21 item 1: an alias inside its own anchor (crashed on the stack)
duration: 1
x: &x {y: [1, *x]}
