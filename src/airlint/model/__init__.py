"""What an airframe says: sections, defines, coefficient arrays, mixing tables, command laws, INDI, includes."""
