"""Readers for the files designers already have: blade geometry tables (CSV, UIUC), polars."""
