// placeholder: scenario runner
