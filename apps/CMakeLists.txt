# apps come later
