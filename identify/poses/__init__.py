"""Poses: batched IK for constrained methods, poses files, and (select.py) optimal selection."""
