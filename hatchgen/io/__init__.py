"""File formats: PNG + JSON export contract, KTX 2.0, atomic writes."""
