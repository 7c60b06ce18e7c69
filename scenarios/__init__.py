"""Bundled scenarios (package data): the paper's demonstrations and examples."""
