# Speech options of the text_to_speech node (espeak-ng), at their defaults; pass another file as
# the node's ~config. Unknown keys are errors.
voice: en            # espeak-ng voice (espeak-ng --voices)
rate_wpm: 160        # [words/min] 80-450; espeak-ng's own default is 175
pitch: 50            # 0-100
volume: 100          # 0-200
word_gap_10ms: 0     # [10 ms] extra pause between words
