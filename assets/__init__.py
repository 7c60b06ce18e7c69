"""Icons and images (package data)."""
