"""Run folders (the results contract), figures, VTK export and summaries.

Reads only run folders; never imports YADE.
"""
