"""Speed and separation monitoring after ISO/TS 15066 (research software, not a certified safety function)."""
