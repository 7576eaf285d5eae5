# Command test set: what people say -> the slots the parser must fill (paper Sec. 5.2), and
# garbled or out-of-domain input that must get a clear reply. Slots not listed must stay empty.
phrasings:
  - say: get me a block
    slots: [{action: get, object: block}]
  - say: Get me the yellow block
    slots: [{action: get, object: block, object_description: yellow}]
  - say: Please pickup the yellow block
    slots: [{action: get, object: block, object_description: yellow}]
  - say: pick up the pink block
    slots: [{action: get, object: block, object_description: pink}]
  - say: grab the blue basket
    slots: [{action: get, object: basket, object_description: blue}]
  - say: take the pink one
    slots: [{action: get, object: object, object_description: pink}]
  - say: fetch the yellow cube
    slots: [{action: get, object: block, object_description: yellow}]
  - say: lift the blue brick please
    slots: [{action: get, object: block, object_description: blue}]
  - say: could you get the blue block
    slots: [{action: get, object: block, object_description: blue}]
  - say: get it
    slots: [{action: get, object: it}]
  - say: pick it up
    slots: [{action: get, object: it}]
  - say: the pink basket
    slots: [{action: get, object: basket, object_description: pink}]
  - say: collect the yellow bin
    slots: [{action: get, object: basket, object_description: yellow}]
  - say: grasp the blue object
    slots: [{action: get, object: object, object_description: blue}]
  - say: take a basket
    slots: [{action: get, object: basket}]
  - say: Put it in the corner
    slots: [{action: put, object: it, target: corner}]
  - say: put it in the upper left hand corner
    slots: [{action: put, object: it, target: corner, target_description: top_left}]
  - say: place it in the top right corner
    slots: [{action: put, object: it, target: corner, target_description: top_right}]
  - say: drop it in the bottom left corner
    slots: [{action: put, object: it, target: corner, target_description: bottom_left}]
  - say: put it down in the lower right corner
    slots: [{action: put, object: it, target: corner, target_description: bottom_right}]
  - say: leave it in the upper right
    slots: [{action: put, object: it, target: corner, target_description: top_right}]
  - say: set it in the lower left
    slots: [{action: put, object: it, target: corner, target_description: bottom_left}]
  - say: put it down
    slots: [{action: put, object: it}]
  - say: drop it
    slots: [{action: put, object: it}]
  - say: release it in the top left corner please
    slots: [{action: put, object: it, target: corner, target_description: top_left}]
  - say: put it in the middle
    slots: [{action: put, object: it, target: middle}]
  - say: place it in the centre
    slots: [{action: put, object: it, target: middle}]
  - say: put it next to the blue block
    slots: [{action: put, object: it, target: object, target_description: blue block}]
  - say: place it beside the pink basket
    slots: [{action: put, object: it, target: object, target_description: pink basket}]
  - say: put it near the yellow block
    slots: [{action: put, object: it, target: object, target_description: yellow block}]
  - say: in the corner
    slots: [{action: put, target: corner}]
  - say: top right corner
    slots: [{action: put, target: corner, target_description: top_right}]
  - say: the upper left corner please
    slots: [{action: put, target: corner, target_description: top_left}]
  - say: put the pink block in the upper left corner
    slots: [{action: put, object: block, object_description: pink, target: corner, target_description: top_left}]
  - say: place the yellow basket in the bottom right corner
    slots: [{action: put, object: basket, object_description: yellow, target: corner, target_description: bottom_right}]
  - say: move the blue block to the top right corner
    slots: [{action: move, object: block, object_description: blue, target: corner, target_description: top_right}]
  - say: bring the pink basket to the lower left corner
    slots: [{action: move, object: basket, object_description: pink, target: corner, target_description: bottom_left}]
  - say: carry the yellow cube to the corner
    slots: [{action: move, object: block, object_description: yellow, target: corner}]
  - say: move the blue one next to the pink block
    slots: [{action: move, object: object, object_description: blue, target: object, target_description: pink block}]
  - say: shift the pink block to the middle
    slots: [{action: move, object: block, object_description: pink, target: middle}]
  - say: Get the Pink block and put it in the upper left hand corner.
    slots: [{action: get, object: block, object_description: pink},
            {action: put, object: it, target: corner, target_description: top_left}]
  - say: get the blue basket and then put it in the top right corner
    slots: [{action: get, object: basket, object_description: blue},
            {action: put, object: it, target: corner, target_description: top_right}]
  - say: take the yellow block and drop it next to the blue basket
    slots: [{action: get, object: block, object_description: yellow},
            {action: put, object: it, target: object, target_description: blue basket}]
  - say: pick up the pink block then place it in the lower left corner
    slots: [{action: get, object: block, object_description: pink},
            {action: put, object: it, target: corner, target_description: bottom_left}]
  - say: put it in the corner, put it in the corner
    slots: [{action: put, object: it, target: corner}, {action: put, object: it, target: corner}]
  - say: This is tidy
    slots: [{action: label, label: true}]
  - say: that's tidy now
    slots: [{action: label, label: true}]
  - say: looks good
    slots: [{action: label, label: true}]
  - say: perfect
    slots: [{action: label, label: true}]
  - say: this is neat
    slots: [{action: label, label: true}]
  - say: this is not tidy
    slots: [{action: label, label: false}]
  - say: it's messy
    slots: [{action: label, label: false}]
  - say: that is wrong
    slots: [{action: label, label: false}]
  - say: get the pnik block
    slots: [{action: get, object: block, object_description: pink}]
  - say: put it in the uper rigth corner
    slots: [{action: put, object: it, target: corner, target_description: top_right}]
  - say: grab the yelow baskett
    slots: [{action: get, object: basket, object_description: yellow}]
  - say: PUT IT IN THE TOP LEFT CORNER!
    slots: [{action: put, object: it, target: corner, target_description: top_left}]
  - say: hey robot, get me the blue cube
    slots: [{action: get, object: block, object_description: blue}]
garbled:
  - make me a coffee
  - what's the weather like
  - open the door
  - xyzzy plugh
  - asdf qwer zxcv
  - sing a song
  - turn on the lights
  - how old are you
  - ""
  - "   "
  - "?!?!"
  - "1234 5678"
  - blorp the flimflam
  - call my daughter
  - vacuum the floor
  - tell me a joke
  - dance for me
  - hmm
  - the the the
  - please and thank you
  - order a pizza
  - where is the kitchen
  - cook dinner
  - wash the dishes
