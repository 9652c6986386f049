# Example executables; each writes CSV and PNG files into its working directory's out/ folder.
