// placeholder: implemented by the plugin work
