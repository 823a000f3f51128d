/* The generated type sources are INTERFACE sources of the idlc target; this file gives the static
   library that wraps them a source of its own. */
typedef int walk_dds_types_anchor;
