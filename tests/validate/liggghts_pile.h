#pragma once
/* A pile LIGGGHTS wrote with its springs (th_liggghts_dump_springs, tests/liggghts_deck.h) turned
 * into what jetsim reads: init.file CSV and init.history. Used by make validate's history and
 * preparation cases (tests/validate/test_history.c, test_preparation.c). */

/* pile_dump's one frame (sorted by id, n_grains grains) as init.file CSV at csv; the walls' springs
 * that are not zero and every grain pair of pairs_dump as init.history at hist (the bottom plane as
 * jetsim's tube_bottom). Returns the rows of hist; *pair_rows receives those of grain pairs. */
int lp_convert(const char *pile_dump, const char *pairs_dump, const char *csv, const char *hist, int n_grains,
               int *pair_rows);
