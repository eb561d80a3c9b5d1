"""The dialogue system of the social robot (Wu et al. 2019, Section III-C and Fig. 2) as a library."""
