// placeholder: renderer
