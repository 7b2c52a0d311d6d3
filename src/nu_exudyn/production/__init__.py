"""From the end of the line to the customer: batches of uniformity records, match mounting, Monte Carlo populations."""
