# The people of one detection (one stereo pair), in header.frame_id at header.stamp (the image's).
Header header
Person[] people
